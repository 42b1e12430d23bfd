"""``screenwatch train model=svm|mlp`` / DVC stage ``train@<model>``.

Fits the fault locator on the simulated training rows (grouped CV, feature selection from
the sensitivity ranking), scores it on the nuisance split (``conf/train``,
:mod:`pipeline.learn.shift`), fits the per-corner state head beside it, writes the bundle
``models/<name>/`` and logs a child run (params, CV and split metrics, features, data hash,
model with signature, registered) under the parent run of this ``dvc repro``.
"""

from __future__ import annotations

import json
import logging
import time
from pathlib import Path

import mlflow
import pandas as pd

from pipeline.config import flatten, to_dict
from pipeline.io.atomic import write_text
from pipeline.learn.corner_state import head_from_config
from pipeline.learn.evaluate import accuracy_by_bins, flat_metrics, write_metrics_json
from pipeline.learn.features import feature_columns
from pipeline.learn.persist import save_estimator
from pipeline.learn.shift import score_split, training_ranges
from pipeline.learn.tracking import (BUNDLE_TAG, child_run, configure, data_hash, file_sha256, log_model,
                                     log_run_context, parent_run, repro_key)
from pipeline.learn.train import fit_model
from pipeline.names import DK_COLUMNS
from pipeline.paths import resolve

log = logging.getLogger(__name__)

EXPERIMENT = "train"


def training_rows(feature_dir: Path) -> pd.DataFrame:
    sim = pd.read_parquet(feature_dir / "sim.parquet")
    t = sim[(sim["dataset"] == "training") & (sim["error"] == "")].reset_index(drop=True)
    if t.empty:
        raise ValueError(f"{feature_dir / 'sim.parquet'} has no usable training rows")
    return t


def load_ranking(reports: Path) -> pd.DataFrame | None:
    path = reports / "sensitivity" / "feature_selection.csv"
    return pd.read_csv(path) if path.exists() else None


def run(cfg) -> dict:
    c = to_dict(cfg)
    name = c["model"]["name"]
    feats_dir = resolve(c["paths"]["features"])
    table = training_rows(feats_dir)
    ranking = load_ranking(resolve(c["paths"]["reports"]))
    features = [f for f in feature_columns(table) if f != "nan_reasons"]
    t0 = time.perf_counter()
    result = fit_model(c["model"], table, ranking=ranking, features=features, random_state=int(c.get("seed", 0)))
    head = head_from_config(c["model"].get("corner_state"), ranking=ranking, random_state=int(c.get("seed", 0)),
                            where=f"model.corner_state of model={name}")
    head.fit(table[features], table[list(DK_COLUMNS)],
             mass_change=table["mass_change"].to_numpy(dtype=float) if "mass_change" in table else None)
    seconds = time.perf_counter() - t0
    cv = dict(result.cv)
    bins = (c.get("train") or {}).get("fault_size_bins")
    if bins and result.oof is not None and "dk" in table:
        # out-of-fold predictions of the faulty runs, by |dk| (the signed largest change)
        oof = result.oof[result.oof["y_true"] != "none"]
        cv["by_fault_size"] = accuracy_by_bins(oof["y_true"], oof["y_pred"], table.loc[oof.index, "dk"].abs(), bins)
    split_cfg = dict((c.get("train") or {}).get("nuisance_split") or {})
    split = None
    if split_cfg.get("enabled", False):
        split = score_split(c["model"], table, ranking=ranking, features=features,
                            fit_max=float(split_cfg["fit_max"]), score_min=float(split_cfg["score_min"]),
                            ranges=training_ranges(c["scenarios"]), random_state=int(c.get("seed", 0)),
                            params=result.params)
    out = resolve(c["paths"]["models"]) / name
    save_estimator(result.estimator, out / "model.joblib")
    save_estimator(head, out / "corner_state.joblib")
    classes = [str(k) for k in getattr(result.estimator, "classes_", [])]
    write_text(out / "features.json", json.dumps(features, indent=1) + "\n")
    cv_flat = flat_metrics({k: v for k, v in cv.items() if k != "search"}, prefix="cv_")
    report_dir = resolve(c["paths"]["reports"]) / "metrics"
    report = {"model": name, "cv": cv, "train_seconds": seconds, "n_train": len(table),
              "n_fit_rows": result.n_rows, "n_search_rows": result.n_search_rows}
    if split is not None:
        report["nuisance_split"] = split
    write_metrics_json(report, report_dir / f"train_{name}.json")

    configure(c["tracking"]["uri"])
    parent = parent_run(EXPERIMENT, repro_key(table), run_name="dvc-repro")
    # the run is found again by the model file's hash (evaluate), so the folder names no run
    tags = {"model": name, BUNDLE_TAG: file_sha256(out / "model.joblib")}
    with child_run(parent, run_name=name, tags=tags, experiment=EXPERIMENT) as run:
        # every composed param (issue 8), less where the files live and Hydra's own settings
        log_run_context(config={k: v for k, v in c.items() if k not in ("hydra", "paths")},
                        table=table, features=features)
        mlflow.log_metrics({k: v for k, v in cv_flat.items() if v == v})
        mlflow.log_metric("train_seconds", seconds)
        if split is not None:
            mlflow.log_metrics({"split_accuracy": split["accuracy"], "split_macro_f1": split["macro_f1"]})
        X_example = table[features].head(5)
        log_model(result.estimator, X_example, name="model",
                  registered_model_name=c["tracking"].get("registered_model") or None,
                  alias=name if c["tracking"].get("registered_model") else None)
        run_id = run.info.run_id
    meta = {"name": name, "features": features, "classes": classes, "feature_config": c["features"],
            "inputs": [f for f in features if f.startswith("input.")], "n_train": len(table),
            "data_hash": data_hash(table), "params": flatten(c["model"])}
    write_text(out / "meta.json", json.dumps(meta, indent=1, default=str) + "\n")
    acc = cv.get("accuracy")
    f1 = cv.get("macro_f1")
    searched_on = f" (searched and cross-validated on {result.n_search_rows})" if result.n_search_rows < result.n_rows else ""
    print(f"train {name}: {result.n_rows} of {len(table)} rows{searched_on}, {len(features)} candidate features, "
          f"{seconds:.1f} s; MLflow run {run_id}; grouped-CV accuracy {acc:.3f}, macro-F1 {f1:.3f}"
          + (f"; nuisance split macro-F1 {split['macro_f1']:.3f} on {split['score_rows']} heavy, hot runs"
             if split is not None else "") + f"; wrote {out}")
    summary = {"model": name, "cv_accuracy": acc, "cv_macro_f1": f1}
    if split is not None:
        summary["split_macro_f1"] = split["macro_f1"]
    return summary
