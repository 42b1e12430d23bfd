"""The whole pipeline, for real: DVC repro of the smoke experiment in a copy of the repo.

Checks that every stage's outputs exist and make sense, that MLflow holds the runs and the
registered model, and that changing one config value dirties exactly the stages that read it.
"""

import json
import os
import re
import shutil
import subprocess
import sys

import pandas as pd
import pytest

from pipeline.paths import repo_root

pytestmark = pytest.mark.slow


def _sh(cmd, cwd, env, timeout=900):
    res = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert res.returncode == 0, f"{' '.join(cmd)} failed:\n{res.stdout[-3000:]}\n{res.stderr[-3000:]}"
    return res.stdout


@pytest.fixture(scope="module")
def smoke_repo(tmp_path_factory):
    src = repo_root()
    dst = tmp_path_factory.mktemp("smoke") / "repo"
    files = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"], cwd=src,
                           capture_output=True, text=True, check=True).stdout.split()
    for f in files:
        if (src / f).is_file():
            (dst / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src / f, dst / f)
    # SCREENWATCH_ROOT relative: DVC runs every stage in the copy's root, and `dvc exp run -S` composes
    # params.yaml with this environment, so an absolute root would bake this machine's paths into the
    # paths-holding params (campaign, ingest, sensitivity) and rerun those stages for nothing.
    env = {**{k: v for k, v in os.environ.items() if k != "SCREENWATCH_REPRO_ID"},
           "SCREENWATCH_ROOT": ".", "MLFLOW_TRACKING_URI": f"sqlite:///{dst}/mlflow.db",
           "GIT_AUTHOR_NAME": "ci", "GIT_AUTHOR_EMAIL": "ci@example.invalid",
           "GIT_COMMITTER_NAME": "ci", "GIT_COMMITTER_EMAIL": "ci@example.invalid"}
    _sh(["git", "init", "-q"], dst, env)
    _sh(["git", "add", "-A"], dst, env)
    _sh(["git", "commit", "-qm", "smoke"], dst, env)
    # the README's main job: compose params.yaml, then dvc repro under one named repro
    out = _sh([sys.executable, "-m", "pipeline.cli", "pipeline", "+experiment=smoke"], dst, env, timeout=1500)
    (dst.parent / "repro_id").write_text(re.search(r"^SCREENWATCH_REPRO_ID=(\S+)$", out, re.M).group(1))
    return dst, env


def test_every_stage_wrote_sensible_outputs(smoke_repo):
    root, _ = smoke_repo
    runs = pd.read_parquet(root / "data/sim/runs.parquet")
    assert (runs["error"] == "").all() and set(runs["dataset"]) == {"sensitivity", "training", "holdout"}
    assert (root / "data/measurements/index.parquet").exists()
    camp = pd.read_parquet(root / "data/features/campaign.parquet")
    assert len(camp) > 0 and camp["fault_corner"].notna().any()
    assert json.loads((root / "reports/sensitivity/metrics.json").read_text())
    for m in ("svm", "mlp", "hgb", "hgb_ref"):
        assert (root / "models" / m / "model.joblib").exists()
        report = json.loads((root / f"reports/metrics/train_{m}.json").read_text())
        split = report["nuisance_split"]
        # The CV's faulty runs, by fault size: the smoke faults are 15-30 %, so every one lands in
        # the bins from 0.15 up, each found by its own dk.
        faulty = sum(v["support"] for k, v in report["cv"]["per_class"].items() if k != "none")
        bins = report["cv"]["by_fault_size"]
        assert sum(b["n"] for b in bins) == faulty > 0, (m, bins)
        assert all(b["n"] == 0 for b in bins if b["hi"] <= 0.15), (m, bins)
        assert split["score_rows"] > 0 and split["fit_rows"] > split["score_rows"], (m, split)
        assert 0.0 <= split["macro_f1"] <= 1.0, (m, split)
    summary = json.loads((root / "reports/metrics/summary.json").read_text())
    majority = summary["baselines"]["majority_holdout"]
    # Macro-F1: the majority class's accuracy rides on the hold-out's class imbalance.
    for m in ("svm", "mlp", "hgb", "hgb_ref"):
        assert summary[m]["holdout_macro_f1"] > majority["macro_f1"] + 0.15, (m, summary[m])
        assert summary[m]["holdout_accuracy"] >= majority["accuracy"], (m, summary[m])
    assert summary["svm"]["campaign_configs_scored"] == 2      # campaign=small writes configs 2 and 3
    # The commissioning reference: one run per training and hold-out scenario, each test paired with
    # its own, and the campaign's Resatec tests read against config 2's cold record.
    refs = pd.read_parquet(root / "data/reference/runs.parquet")
    tests = runs[runs["dataset"].isin(["training", "holdout"])]
    assert len(refs) == len(tests.drop_duplicates(["dataset", "group"])) and (refs["error"] == "").all()
    assert set(refs["fault_corner"]) == {"none"} and (refs["mass_change"] == 0).all()
    pairing = json.loads((root / "data/paired/pairing.json").read_text())
    assert pairing["n_paired"] == pairing["n_tests"] == len(tests) and pairing["campaign"]["records"]["resatec"] == 2
    pc = pd.read_parquet(root / "data/paired/campaign.parquet")
    assert set(pc["reference_config"]) == {2} and len(pc) == len(camp)
    ref_report = json.loads((root / "reports/metrics/hgb_ref.json").read_text())
    assert ref_report["reference"]["n_paired"] == pairing["n_paired"]
    assert ref_report["holdout"]["n"] == len(runs[runs["dataset"] == "holdout"])
    # The per-state reading scores each simulated hold-out state once, over its repeat tests.
    hold = runs[runs["dataset"] == "holdout"]
    hgb = json.loads((root / "reports/metrics/hgb.json").read_text())
    assert (hgb["holdout"]["n"], hgb["holdout_per_state"]["n"]) == (len(hold), hold["group"].nunique())
    assert hgb["holdout_per_state"]["n"] < hgb["holdout"]["n"]
    assert summary["hgb"]["holdout_state_macro_f1"] == hgb["holdout_per_state"]["macro_f1"]
    # The hold-out figure's interval resamples its scenarios, not its tests.
    iv = hgb["holdout_interval"]
    assert (iv["n_groups"], iv["estimate"]) == (hold["group"].nunique(), hgb["holdout"]["macro_f1"])
    assert iv["low"] <= iv["estimate"] <= iv["high"]
    assert (summary["hgb"]["holdout_macro_f1_low"], summary["hgb"]["holdout_macro_f1_high"]) == (iv["low"], iv["high"])
    # The experiment's option_overrides reached the swapped train@hgb (params.yaml's model is svm).
    hgb_params = json.loads((root / "models/hgb/meta.json").read_text())["params"]
    assert (hgb_params["estimator.max_iter"], hgb_params["estimator.learning_rate"]) == (150, 0.1)
    mlp_params = json.loads((root / "models/mlp/meta.json").read_text())["params"]
    assert mlp_params["estimator.n_members"] == 2


def test_mlflow_has_the_runs_and_the_registered_model(smoke_repo):
    import mlflow
    from mlflow.tracking import MlflowClient

    from pipeline.learn import tracking

    root, env = smoke_repo
    mlflow.set_tracking_uri(env["MLFLOW_TRACKING_URI"])
    client = MlflowClient(env["MLFLOW_TRACKING_URI"], registry_uri=env["MLFLOW_TRACKING_URI"])
    names = {e.name for e in client.search_experiments()}
    assert {"simulate", "sensitivity", "train"} <= names
    train = client.get_experiment_by_name("train")
    runs = client.search_runs([train.experiment_id])
    children = [r for r in runs if "mlflow.parentRunId" in r.data.tags]
    assert {r.data.tags.get("model") for r in children} == {"svm", "mlp", "hgb", "hgb_ref"}
    assert all("split_macro_f1" in r.data.metrics for r in children)
    # where the errors lie, per bin: the grouped CV's by fault size (train), the hold-out's by three (evaluate)
    for r in children:
        keys = set(r.data.metrics)
        assert any(k.startswith("cv_by_fault_size.") for k in keys), sorted(keys)
        assert {p.split(".")[0] for p in keys if p.startswith("holdout_by_")} == {
            "holdout_by_fault_size", "holdout_by_mass_change", "holdout_by_iso_temp_c"}, sorted(keys)
        assert {"holdout_macro_f1_low", "holdout_macro_f1_high"} <= keys, sorted(keys)
    assert len({r.data.tags["mlflow.parentRunId"] for r in children}) == 1
    # each run is found by its model file's hash (evaluate logged the holdout_by_ metrics above through
    # it), and the model folder names no run, so a retrain of the same code and data hashes the same
    for r in children:
        folder = root / "models" / r.data.tags["model"]
        assert r.data.tags[tracking.BUNDLE_TAG] == tracking.file_sha256(folder / "model.joblib")
        assert not any("run" in k for k in json.loads((folder / "meta.json").read_text())), folder
    parent = client.get_run(children[0].data.tags["mlflow.parentRunId"])
    assert parent.data.tags["screenwatch.repro_key"] == (root.parent / "repro_id").read_text()   # the name it printed
    # one version per trained model (stages, which get_latest_versions read, are deprecated in MLflow)
    versions = client.search_model_versions("name='isolator-locator'")
    assert len(versions) == 4, [(v.version, v.run_id) for v in versions]
    assert {v.run_id for v in versions} == {r.info.run_id for r in children}
    # each kind's alias points at its own version, whichever trained last
    by_kind = {r.data.tags["model"]: r.info.run_id for r in children}
    assert {k: client.get_model_version_by_alias("isolator-locator", k).run_id for k in by_kind} == by_kind
    # all composed params, not only the model's: the split settings and the seed shape split_macro_f1
    assert all({"train.nuisance_split.fit_max", "seed", "scenarios.n_runs"} <= set(r.data.params) for r in children)


def test_changed_config_dirties_exactly_the_stages_that_read_it(smoke_repo):
    import yaml

    root, env = smoke_repo
    assert json.loads(_sh(["dvc", "status", "--json"], root, env)) == {}
    original = (root / "params.yaml").read_text()
    try:
        for key, value, expect in ((("sensitivity", "report", "top_n"), 7, {"sensitivity"}),
                                   (("evaluate", "max_nan_fraction"), 0.4, {"evaluate"}),
                                   (("train", "nuisance_split", "score_min"), 0.8,
                                    {"train@svm", "train@mlp", "train@hgb", "train_reference"}),
                                   (("scenarios", "temperature", "reference_c"), 21.0,
                                    {"simulate", "simulate_reference", "train@svm", "train@mlp", "train@hgb",
                                     "train_reference"}),
                                   (("features", "orbit", "trim_s"), 0.6,
                                    {"simulate", "simulate_reference", "features", "train@svm", "train@mlp",
                                     "train@hgb", "train_reference"}),
                                   (("reference", "seed"), 5, {"simulate_reference"}),
                                   (("reference", "campaign", "condition"), "hot", {"pair_reference"})):
            p = yaml.safe_load(original)
            node = p
            for k in key[:-1]:
                node = node[k]
            node[key[-1]] = value
            (root / "params.yaml").write_text(yaml.safe_dump(p, sort_keys=False))
            status = json.loads(_sh(["dvc", "status", "--json"], root, env))
            # e.g. {"sensitivity": [{"changed deps": {"params.yaml": {"sensitivity": "modified"}}}]}
            changed = {stage for stage, items in status.items() for i in items
                       if isinstance(i, dict) and "params.yaml" in i.get("changed deps", {})}
            assert changed == expect, (key, status)
    finally:
        (root / "params.yaml").write_text(original)


def test_dvc_exp_run_set_reaches_the_stage_that_reads_it(smoke_repo):
    import yaml

    root, env = smoke_repo
    out = _sh(["dvc", "exp", "run", "-S", "+experiment=smoke", "-S", "evaluate.max_nan_fraction=0.45"], root, env)
    assert re.findall(r"Running stage '([^']+)'", out) == ["evaluate"], out[-3000:]
    assert yaml.safe_load((root / "params.yaml").read_text())["evaluate"]["max_nan_fraction"] == 0.45
    shown = json.loads(_sh(["dvc", "exp", "show", "--json"], root, env))
    exps = [x for row in shown for e in (row.get("experiments") or []) for x in e["revs"]]
    assert len(exps) == 1, [x.get("name") for x in exps]
    data = exps[0]["data"]
    assert data["params"]["params.yaml"]["data"]["evaluate"]["max_nan_fraction"] == 0.45
    # the experiment's own metrics, read from its commit: they are in git, not only in the workspace
    summary = data["metrics"]["reports/metrics/summary.json"]
    assert "data" in summary, summary
    assert summary["data"]["hgb"] == json.loads((root / "reports/metrics/summary.json").read_text())["hgb"]
