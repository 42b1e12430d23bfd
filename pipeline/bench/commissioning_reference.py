"""The commissioning-reference study: a screen read against its own record from when its mounts were new.

The large-holdout study (:mod:`pipeline.bench.large_holdout`) found that the 2 % healthy
corner scatter costs the shipped trees most (0.898 -> 0.934 without it).  The scatter is a
property of each screen, so a plant can cancel it: record the screen when its isolators are
new (commissioning) and read every later test against that record.  Here each training
scenario gets one such reference run: the same preset, healthy scatter and weight setting,
no fault, a clean screen (no build-up, no CG shift) with isolators and motors at 10-25 C,
and its own speed, motor phase, sensor-noise level and seed.  The trees' front end
(normaliser, mode slots, contrasts), fitted on the test rows, maps both the test and its
reference; the trees, with the configured parameters, get ``[Z_test, Z_test - Z_ref]``.

The study first simulated those references and did that arithmetic itself.  Since it earned
its issue, they are the shipped ``simulate_reference`` and ``pair_reference`` stages' runs
(``data/paired``, the same draws) and the arithmetic is :class:`pipeline.reference.locator.ReferenceLocator`
(``model=hgb_ref``), so the study now fits the two shipped models on each nuisance split
(:func:`pipeline.learn.shift.fit_split`): ``model=hgb`` on the tests alone as the control, and
``model=hgb_ref`` on the same tests beside their references.  On the train stage's split each
arm is that stage's own ``nuisance_split`` figure.

The rule, fixed before the first figure: the reference earns its own issue if the trees gain
on both nuisance splits (the train stage's, and fit <= 0.45 / score >= 0.65) with a mean gain
of at least 0.01.  It earned it; ``hgb_ref`` is the shipped result.

``python -m pipeline.bench commissioning-reference`` writes
``reports/bench/commissioning-reference.json``.  A model study, run by hand; no DVC stage.
About 16 minutes on 2 cores (four fits; it needs ``data/paired``).
"""

from __future__ import annotations

import numpy as np

#: (fit_max, score_min): ``None`` is the train stage's (``conf/train``), then a wider split.
SPLITS: tuple = (None, (0.45, 0.65))


def arm(inp, fit_max: float, score_min: float) -> tuple[dict, object]:
    """One model fitted on a split's light, cool rows and scored on its heavy, hot ones: macro-F1,
    the 8-12 % faults' accuracy and the ``none`` recall; also the fitted estimator."""
    from pipeline.learn.shift import fit_split, scores
    from pipeline.learn.features import feature_columns

    features = [f for f in feature_columns(inp.table) if f != "nan_reasons"]   # the train stage's columns
    fit = fit_split(inp.cfg["model"], inp.table, ranking=inp.ranking, fit_max=fit_max, score_min=score_min,
                    ranges=inp.ranges, features=features, random_state=int(inp.cfg.get("seed", 0)))
    truth, pred = fit.far["fault_corner"].astype(str).to_numpy(), fit.predict()
    faulty, size, ok = truth != "none", fit.far["dk"].abs().to_numpy(), pred == truth
    return {"macro_f1": scores(truth, pred)["macro_f1"], "seconds": fit.seconds, "fit_rows": fit.split_rows,
            "score_rows": len(fit.far), "accuracy_dk_8_12": float(ok[faulty & (size < 0.12)].mean()),
            "recall_none": float(ok[~faulty].mean())}, fit.result.estimator


def run() -> dict:
    from pipeline.bench.studies import split_limits, study_inputs

    control, reference = study_inputs("hgb"), study_inputs("hgb_ref", "paths=paired")
    # the same tests on both arms: the pairing dropped none (or the arms would differ by more than the reference)
    same = ["run_id", "group", "fault_corner"]
    if not control.table[same].equals(reference.table[same]):
        raise ValueError("the paired training table (data/paired) does not hold the same tests, in the same order, "
                         "as data/features: rerun `dvc repro pair_reference`")
    out: dict = {"n_tests": len(control.table), "n_references": int(reference.table["group"].nunique())}
    for key, fit_max, score_min in split_limits(control.cfg, SPLITS):
        res: dict = {}
        res["control"], _ = arm(control, fit_max, score_min)
        res["reference"], est = arm(reference, fit_max, score_min)
        res["delta_columns"] = int(est.delta_keep_.sum())
        res["gain"] = res["reference"]["macro_f1"] - res["control"]["macro_f1"]
        for name in ("control", "reference"):
            print(f"{key} {name}: {res[name]}", flush=True)
        out[key] = res
    gains = [out[k]["gain"] for k, _, _ in split_limits(control.cfg, SPLITS)]
    out["mean_gain"] = float(np.mean(gains))
    out["earns_an_issue"] = bool(min(gains) > 0 and out["mean_gain"] >= 0.01)
    return out
