"""Scoring with a model from the MLflow registry, and `mlflow models predict` on a feature table."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

mlflow = pytest.importorskip("mlflow")

from pipeline.learn import tracking  # noqa: E402
from pipeline.scoring import ScoreConfig, load_locator, score_paths  # noqa: E402
from pipeline.scoring.locator import ModelNotFound  # noqa: E402
from tests.scoring.helpers import fit_locator  # noqa: E402

NAME = "isolator-locator-test"


@pytest.fixture(scope="module")
def registry(tmp_path_factory, table):
    root = tmp_path_factory.mktemp("mlflow")
    uri = f"sqlite:///{root}/mlflow.db"
    tracking.configure(uri)
    est, feats = fit_locator(table)
    with tracking.child_run(None, "toy", experiment="train"):
        tracking.log_model(est, table[feats], registered_model_name=NAME, alias="hgb")
    yield uri, est, feats
    mlflow.set_tracking_uri(None)


def test_registry_uri_scores(registry, batch, bundle, tmp_path):
    uri, est, feats = registry
    tracking.configure(uri)
    loc = load_locator(f"models:/{NAME}/latest")
    assert loc.features == feats and loc.classes[0] == "none"
    assert load_locator(f"models:/{NAME}@hgb").features == feats      # the kind's alias, as scoring defaults to
    res = score_paths([batch["good1"], batch["corrupt"]], loc, ScoreConfig(plots=False))
    t = res.table
    assert t["status"].tolist() == ["ok", "error"]
    p = t.loc[0, [f"p_{c}" for c in loc.classes]].to_numpy(dtype=float)
    assert p.sum() == pytest.approx(1.0)
    assert t.loc[0, "predicted_corner"] == "none"       # good1's modes sit at the toy's `none` (0.90)
    # the registry's copy scores as the same fit saved as a local bundle does
    local = score_paths([batch["good1"]], load_locator(bundle), ScoreConfig(plots=False)).table
    np.testing.assert_allclose(p, local.loc[0, [f"p_{c}" for c in loc.classes]].to_numpy(dtype=float), atol=1e-12)
    with pytest.raises(ModelNotFound, match=f"models:/{NAME}-missing/latest"):
        load_locator(f"models:/{NAME}-missing/latest")


def test_stage_with_registry_uri(registry, batch, tmp_path):
    from pipeline.stages import score as stage
    from tests.scoring.test_score import _cfg

    uri, _, _ = registry
    ov = stage.parse_score_args([str(batch["good1"]), "--model", f"models:/{NAME}/latest", "--out", str(tmp_path)])
    s = stage.run(_cfg([*ov, f"tracking.uri={uri}", "score.plots=false"]))
    assert s["ok"] == 1 and s["n_failed"] == 0


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("mlflow") is None and not os.path.exists(os.path.join(os.path.dirname(sys.executable), "mlflow")),
                    reason="mlflow CLI not installed")  # fmt: skip
def test_mlflow_models_predict_cli(registry, table, tmp_path):
    uri, est, feats = registry
    X = table[feats].head(4).astype(float)
    X.iloc[0, 0] = np.nan
    X.to_csv(tmp_path / "features.csv", index=False)
    exe = shutil.which("mlflow") or os.path.join(os.path.dirname(sys.executable), "mlflow")
    env = {**os.environ, "MLFLOW_TRACKING_URI": uri}
    r = subprocess.run([exe, "models", "predict", "-m", f"models:/{NAME}/latest", "-i", str(tmp_path / "features.csv"),
                        "-t", "csv", "--env-manager", "local", "-o", str(tmp_path / "pred.json")],
                       env=env, capture_output=True, text=True, timeout=180)  # fmt: skip
    assert r.returncode == 0, r.stderr[-2000:]
    import json

    out = json.loads((tmp_path / "pred.json").read_text())
    pred = pd.DataFrame(out["predictions"] if isinstance(out, dict) else out)
    assert pred["fault_corner"].tolist() == list(est.predict(X))
    np.testing.assert_allclose(pred[[c for c in pred.columns if c.startswith("p_")]].sum(axis=1), 1.0, atol=1e-9)
