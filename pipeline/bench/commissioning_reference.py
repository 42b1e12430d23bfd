"""The commissioning-reference study: a screen read against its own record from when its mounts were new.

The large-holdout study (:mod:`pipeline.bench.large_holdout`) found that the 2 % healthy
corner scatter costs the shipped trees most (0.898 -> 0.934 without it).  The scatter is a
property of each screen, so a plant can cancel it: record the screen when its isolators are
new (commissioning) and read every later test against that record.  Here each training
scenario gets one such reference run: the same preset, healthy scatter and weight setting,
no fault, a clean screen (no build-up, no CG shift) with isolators and motors at 10-25 C,
and its own speed, motor phase, sensor-noise level and seed.  The trees' front end
(normaliser, mode slots, contrasts), fitted on the test rows, maps both the test and its
reference; the trees, with the configured parameters, get ``[Z_test, Z_test - Z_ref]``.  The
control is the same code path on ``Z_test`` alone, which reproduces the train stage's
nuisance-split figure.

The rule, fixed before the first figure: the reference earns its own issue if the trees gain
on both nuisance splits (the train stage's, and fit <= 0.45 / score >= 0.65) with a mean gain
of at least 0.01.  It is a study, not a shipped option: a reference input would need the
scoring CLI, the campaign (whose healthy configs would be the references) and the hold-out
to carry one.

``python -m pipeline.bench commissioning-reference`` writes
``reports/bench/commissioning-reference.json``.  A model study, run by hand; no DVC stage.
About 30 minutes on 2 cores (8 000 reference runs, then four fits).
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

#: (fit_max, score_min): ``None`` is the train stage's (``conf/train``), then a wider split.
SPLITS: tuple = (None, (0.45, 0.65))
HGB_PARAMS = ("learning_rate", "max_iter", "max_leaf_nodes", "min_samples_leaf", "l2_regularization",
              "max_features", "early_stopping", "class_weight", "random_state")


def score_split(cfg: dict, table: pd.DataFrame, refs: pd.DataFrame, fit_max: float, score_min: float,
                ranges: dict, features: list[str]) -> dict:
    """Control and reference trees on one nuisance split: macro-F1, small-fault and `none` accuracy."""
    from sklearn.ensemble import HistGradientBoostingClassifier
    from sklearn.pipeline import Pipeline

    from pipeline.learn.gbt import make_hgb
    from pipeline.learn.shift import scores, split_masks
    from pipeline.learn.svm import group_fit_params
    from pipeline.reference.locator import spread_columns

    est = {k: v for k, v in cfg["model"]["estimator"].items() if k != "_target_"}
    front = Pipeline([s for s in make_hgb(**est).steps if s[0] not in ("select", "clf")])
    fit, far = split_masks(table, fit_max, score_min, ranges)
    tf, tr = table[fit].reset_index(drop=True), table[far].reset_index(drop=True)
    y_fit = tf["fault_corner"].astype(str).to_numpy()
    front.fit(tf[features].astype(float), y_fit, **group_fit_params(front, None, tf["mass_change"].to_numpy()))
    by_group = refs.set_index("group")

    def Z(t: pd.DataFrame) -> np.ndarray:
        return np.asarray(front.transform(t[features].astype(float)), dtype=float)

    z_fit, z_far = Z(tf), Z(tr)
    d_fit = z_fit - Z(by_group.loc[tf["group"]].reset_index())
    d_far = z_far - Z(by_group.loc[tr["group"]].reset_index())
    keep = spread_columns(d_fit)
    truth = tr["fault_corner"].astype(str).to_numpy()
    faulty, size = truth != "none", tr["dk"].abs().to_numpy()
    out: dict = {"fit_rows": len(tf), "score_rows": len(tr), "delta_columns": int(keep.sum())}
    hp = {k: est[k] for k in HGB_PARAMS}
    for arm, (a, b) in {"control": (z_fit, z_far),
                        "reference": (np.hstack([z_fit, d_fit[:, keep]]), np.hstack([z_far, d_far[:, keep]]))}.items():
        t0 = time.perf_counter()
        pred = HistGradientBoostingClassifier(**hp).fit(a, y_fit).predict(b)
        ok = pred == truth
        out[arm] = {"macro_f1": scores(truth, pred)["macro_f1"], "seconds": time.perf_counter() - t0,
                    "accuracy_dk_8_12": float(ok[faulty & (size < 0.12)].mean()), "recall_none": float(ok[~faulty].mean())}
        print(f"fit<={fit_max},score>={score_min} {arm}: {out[arm]}", flush=True)
    out["gain"] = out["reference"]["macro_f1"] - out["control"]["macro_f1"]
    return out


def run() -> dict:
    from pipeline.bench.studies import split_limits, study_inputs
    from pipeline.paths import resolve
    from pipeline.reference.runs import reference_specs
    from pipeline.stages.evaluate import load_trained
    from pipeline.stages.simulate_reference import simulate_table

    inp = study_inputs("hgb")
    t0 = time.perf_counter()
    ref, lim = inp.cfg["reference"], inp.cfg["reference"]["commissioning_c"]   # the simulate_reference stage's draws
    refs = simulate_table(reference_specs(inp.cfg["scenarios"], "training", seed=int(ref["seed"]),
                                          commissioning_c=(float(lim["min"]), float(lim["max"]))),
                          inp.cfg, desc="commissioning-reference")
    out: dict = {"n_references": len(refs), "n_failed": int((refs["error"] != "").sum()),
                 "simulate_seconds": time.perf_counter() - t0}
    print(f"references: {out['n_references']} runs, {out['n_failed']} failed, {out['simulate_seconds']:.0f} s", flush=True)
    refs = refs[refs["error"] == ""]
    features = load_trained(resolve(inp.cfg["paths"]["models"]), "hgb")[1]["features"]
    table = inp.table[inp.table["group"].isin(refs["group"])].reset_index(drop=True)
    for key, fit_max, score_min in split_limits(inp.cfg, SPLITS):
        out[key] = score_split(inp.cfg, table, refs, fit_max, score_min, inp.ranges, features)
    gains = [out[k]["gain"] for k, _, _ in split_limits(inp.cfg, SPLITS)]
    out["mean_gain"] = float(np.mean(gains))
    out["earns_an_issue"] = bool(min(gains) > 0 and out["mean_gain"] >= 0.01)
    return out
