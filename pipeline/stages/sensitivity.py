"""``screenwatch sensitivity`` / DVC stage ``sensitivity``: the thesis's Section 4.3 study.

Reads the feature tables; the model-based ranking sees the training rows only, so the
hold-out never leaks into feature selection.
"""

from __future__ import annotations

import mlflow
import pandas as pd

from pipeline.config import to_dict
from pipeline.learn.tracking import configure, get_or_create_experiment, log_run_context
from pipeline.paths import resolve
from pipeline.sensitivity.report import log_to_mlflow, write_reports
from pipeline.sensitivity.study import run_study


def run(cfg) -> dict:
    c = to_dict(cfg)
    scfg = c["sensitivity"]
    feats = resolve(c["paths"]["features"])
    sim = pd.read_parquet(feats / "sim.parquet")
    sens_rows = sim[sim["dataset"] == "sensitivity"]
    training = sim[(sim["dataset"] == "training") & (sim["error"] == "")]
    camp_path = feats / "campaign.parquet"
    campaign = None
    if camp_path.exists():
        campaign = pd.read_parquet(camp_path)
        campaign = campaign[campaign["kind"] == "operational"] if "kind" in campaign else campaign
    # The model-based ranking also weighs the corner shares, which lie outside the thesis's bins.
    model_feats = [col for col in training.columns if "." in col and not col.startswith("input.")
                   and training[col].notna().any()]
    study_cfg = {**scfg, "model_ranking": {**(scfg.get("model_ranking") or {}), "features": model_feats}}
    results = run_study(study_cfg, sim_table=sens_rows, campaign_table=campaign, training_table=training)
    rep = scfg.get("report", {})
    out_dir = resolve(rep.get("out_dir", "reports/sensitivity"))
    written = write_reports(results, out_dir, box_min_features=int(rep.get("box_min_features", 4)),
                            top_n=int(rep.get("top_n", 25)))
    configure(c["tracking"]["uri"])
    exp = get_or_create_experiment(rep.get("mlflow_experiment", "sensitivity"))
    with mlflow.start_run(experiment_id=exp, run_name="sensitivity"):
        log_run_context(config={"sensitivity": scfg, "features": c["features"]}, table=sens_rows)
        log_to_mlflow(out_dir)
    print(f"sensitivity: {len(sens_rows)} simulated runs, {0 if campaign is None else len(campaign)} campaign "
          f"measurements, {len(training)} training rows; wrote {len(written)} files to {out_dir}")
    return {"n_files": len(written)}
