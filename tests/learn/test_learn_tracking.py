"""MLflow round trip against a local sqlite store (one quick end-to-end test)."""

import os

import numpy as np
import pytest

mlflow = pytest.importorskip("mlflow")

from pipeline.learn import tracking  # noqa: E402
from pipeline.learn.evaluate import metrics, plot_confusion_matrix  # noqa: E402
from pipeline.learn.svm import make_svm  # noqa: E402


def test_data_hash_is_stable_and_sensitive(toy):
    h = tracking.data_hash(toy)
    assert h == tracking.data_hash(toy.copy()) and len(h) == 64
    changed = toy.copy()
    changed.iloc[0, 0] = 123.0
    assert tracking.data_hash(changed) != h
    assert tracking.data_hash(toy.rename(columns={"group": "grp"})) != h


def test_repro_key_is_the_pipelines_name_else_the_code_and_data(toy, monkeypatch):
    # screenwatch pipeline names its repro, so a commit landing mid-repro cannot split the parent run
    monkeypatch.setenv(tracking.REPRO_ENV, "pipeline-20261218T030000Z-ab12cd34")
    assert tracking.repro_key(toy) == "pipeline-20261218T030000Z-ab12cd34"
    monkeypatch.setenv(tracking.REPRO_ENV, "  ")          # blank counts as unset
    commit, data = tracking.repro_key(toy).split(":")
    assert data == tracking.data_hash(toy) and commit == (tracking.git_commit() or "nogit")
    monkeypatch.delenv(tracking.REPRO_ENV)
    assert tracking.repro_key(toy) == f"{commit}:{data}"
    assert tracking.repro_key(toy.iloc[:-1]) != tracking.repro_key(toy)


def test_git_commit_is_dirty_for_code_and_config_not_for_dvcs_own_outputs(tmp_path, monkeypatch):
    # DVC rewrites dvc.lock and the committed metrics under reports/ itself (train deletes its
    # train_<model>.json before it runs), so those must not mark every bare `dvc repro` dirty
    import subprocess

    def git(*args):
        subprocess.run(["git", *args], cwd=tmp_path, check=True, capture_output=True,
                       env={**os.environ, "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@example.invalid",
                            "GIT_COMMITTER_NAME": "t", "GIT_COMMITTER_EMAIL": "t@example.invalid"})

    (tmp_path / "reports" / "metrics").mkdir(parents=True)
    (tmp_path / "reports" / "bench").mkdir()
    for f, text in (("code.py", "x = 1\n"), ("params.yaml", "a: 1\n"), ("dvc.lock", "v: 1\n"),
                    ("reports/metrics/train_svm.json", "{}\n"), ("reports/bench/study.json", "{}\n")):
        (tmp_path / f).write_text(text)
    git("init", "-q")
    git("add", "-A")
    git("commit", "-qm", "init")
    sha = tracking.git_commit(tmp_path)
    assert sha and not sha.endswith("+dirty")
    (tmp_path / "dvc.lock").write_text("v: 2\n")
    (tmp_path / "reports/metrics/train_svm.json").unlink()
    assert tracking.git_commit(tmp_path) == sha
    monkeypatch.setenv("GIT_LITERAL_PATHSPECS", "1")     # would read ':(exclude)dvc.lock' as a file name
    assert tracking.git_commit(tmp_path) == sha
    (tmp_path / "reports/bench/study.json").write_text('{"a": 1}\n')   # a hand-written study is not DVC's
    assert tracking.git_commit(tmp_path) == sha + "+dirty"
    git("checkout", "reports/bench/study.json")
    (tmp_path / "params.yaml").write_text("a: 2\n")
    assert tracking.git_commit(tmp_path) == sha + "+dirty"
    git("checkout", "params.yaml")
    (tmp_path / "code.py").write_text("x = 2\n")
    assert tracking.git_commit(tmp_path) == sha + "+dirty"


def test_flatten_params_nested_and_omegaconf():
    from omegaconf import OmegaConf

    cfg = OmegaConf.create({"model": {"estimator": {"C": 10.0, "hidden": [64, 32]}, "name": "svm"}})
    flat = tracking.flatten_params(cfg)
    assert flat == {"model.estimator.C": "10.0", "model.estimator.hidden": "[64, 32]",
                    "model.name": "svm"}


def test_log_register_and_load_round_trip(toy, features, tmp_path, monkeypatch):
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    uri = f"sqlite:///{tmp_path}/mlflow.db"
    tracking.configure(uri)
    try:
        model = make_svm(k_features=8).fit(toy[features], toy["fault_corner"])
        pred = model.predict(toy[features])
        m = metrics(toy["fault_corner"], pred, model.predict_proba(toy[features]),
                    proba_classes=model.classes_)
        parent = tracking.parent_run("train", repro_key="abc123")
        assert tracking.parent_run("train", repro_key="abc123") == parent
        with tracking.child_run(parent, "svm") as run:
            tracking.log_run_context({"model": {"name": "svm", "C": 10.0}}, toy, features)
            logged = tracking.log_metrics(m, prefix="train.")
            assert "train.recall.F2R" in logged and "train.confusion_matrix" not in str(logged)
            tracking.log_figure(plot_confusion_matrix(toy["fault_corner"], pred, tmp_path / "cm.png"))
            info = tracking.log_model(model, toy[features], registered_model_name="isolator-locator")
        assert info.signature is not None
        r = mlflow.get_run(run.info.run_id)
        assert r.data.tags["mlflow.parentRunId"] == parent
        assert r.data.params["data_hash"] == tracking.data_hash(toy)
        assert r.data.metrics["train.accuracy"] == pytest.approx(m["accuracy"])
        arts = {a.path for a in mlflow.MlflowClient().list_artifacts(run.info.run_id)}
        assert {"features.txt", "figures"} <= arts
        assert str(tmp_path) in mlflow.get_experiment_by_name("train").artifact_location

        again = tracking.load_model("models:/isolator-locator/latest")
        np.testing.assert_array_equal(again.predict_proba(toy[features]),
                                      model.predict_proba(toy[features]))
        pyfunc = mlflow.pyfunc.load_model(info.model_uri)
        sample = toy[features].head(5).copy()
        sample.iloc[0, 0] = np.nan
        out = pyfunc.predict(sample)
        assert list(out.columns) == ["fault_corner"] + [f"p_{c}" for c in
                                                        ("none", "F1R", "F1L", "F2R", "F2L", "all")]
        np.testing.assert_array_equal(out["fault_corner"].to_numpy(), model.predict(sample))
        path = tracking.save_estimator(model, tmp_path / "models" / "svm.joblib")
        np.testing.assert_array_equal(tracking.load_model(path).predict(sample), model.predict(sample))
    finally:
        mlflow.set_tracking_uri(None)


def test_the_environments_store_wins_over_the_committed_one(tmp_path, monkeypatch):
    # params.yaml is composed without MLFLOW_TRACKING_URI, so stages pass the embedded store
    chosen = f"sqlite:///{tmp_path}/chosen.db"
    monkeypatch.setenv("MLFLOW_TRACKING_URI", chosen)
    try:
        assert tracking.configure("sqlite:///./mlflow.db") == chosen
        assert mlflow.get_tracking_uri() == chosen
        monkeypatch.delenv("MLFLOW_TRACKING_URI")
        assert tracking.configure(f"sqlite:///{tmp_path}/other.db") == f"sqlite:///{tmp_path}/other.db"
    finally:
        mlflow.set_tracking_uri(None)


def test_each_kind_keeps_its_alias_when_another_registers_later(toy, features, tmp_path, monkeypatch):
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    tracking.configure(f"sqlite:///{tmp_path}/mlflow.db")
    try:
        narrow = make_svm(k_features=4).fit(toy[features], toy["fault_corner"])
        wide = make_svm(k_features=8).fit(toy[features], toy["fault_corner"])
        for name, model in (("hgb", narrow), ("svm", wide)):
            with tracking.child_run(None, name, experiment="train"):
                tracking.log_model(model, toy[features], alias=name)
        client = mlflow.MlflowClient()
        assert str(client.get_model_version_by_alias("isolator-locator", "hgb").version) == "1"
        assert str(client.get_model_version_by_alias("isolator-locator", "svm").version) == "2"
        # `latest` follows whichever kind trained last; the alias does not
        for uri, model in (("models:/isolator-locator@hgb", narrow), ("models:/isolator-locator/latest", wide)):
            np.testing.assert_array_equal(tracking.load_model(uri).predict_proba(toy[features]),
                                          model.predict_proba(toy[features]))
        with pytest.raises(ValueError, match="alias 'x' needs a registered_model_name"):
            with tracking.child_run(None, "x", experiment="train"):
                tracking.log_model(narrow, toy[features], registered_model_name=None, alias="x")
    finally:
        mlflow.set_tracking_uri(None)


def test_a_model_file_finds_the_newest_run_that_trained_it(toy, features, tmp_path, monkeypatch):
    # the model folder names no run (so a retrain on the same code and data gives the same DVC hash);
    # evaluate finds the run by the file's SHA-256 instead
    import hashlib
    import time

    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    tracking.configure(f"sqlite:///{tmp_path}/mlflow.db")
    try:
        a = tracking.save_estimator(make_svm(k_features=4).fit(toy[features], toy["fault_corner"]), tmp_path / "a.joblib")
        b = tracking.save_estimator(make_svm(k_features=8).fit(toy[features], toy["fault_corner"]), tmp_path / "b.joblib")
        assert tracking.file_sha256(a) == hashlib.sha256(a.read_bytes()).hexdigest() != tracking.file_sha256(b)
        assert tracking.find_bundle_run(a, "train") is None          # no such experiment yet
        ids = []
        for path in (a, b, a):                                          # a trained twice: the newer run wins
            with tracking.child_run(None, "svm", tags={tracking.BUNDLE_TAG: tracking.file_sha256(path)},
                                    experiment="train") as run:
                ids.append(run.info.run_id)
            time.sleep(0.01)                                            # distinct start times
        assert tracking.find_bundle_run(a, "train") == ids[2]
        assert tracking.find_bundle_run(b, "train") == ids[1]
        c = tmp_path / "c.joblib"
        c.write_bytes(a.read_bytes() + b"\0")
        assert tracking.find_bundle_run(c, "train") is None
        assert tracking.find_bundle_run(a, "simulate") is None
    finally:
        mlflow.set_tracking_uri(None)
