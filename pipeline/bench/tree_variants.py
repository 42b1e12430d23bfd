"""The trees' variants study: three changes to the configured HGB, scored on the nuisance split.

The configured trees (``conf/model/hgb.yaml``) score 0.893 macro-F1 on the simulated
hold-out, short of issue 8's 0.9, and lose most on the small faults.  This study scores
one change at a time (:data:`VARIANTS`) against the configured model on the train stage's
nuisance split and a wider one (:mod:`pipeline.learn.shift`: a hold-out inside training,
beyond its build-up and heat, so the simulated hold-out is not looked at).  A variant whose
fit draws random numbers (feature subsampling) is scored over :data:`SEEDS`; the others are
deterministic.  (More rounds and more leaves were tried before the coast shapes, and tied:
README.)  The adoption rule was written before the first figure: the largest mean gain
over the two splits, if it is at least 0.01, positive on each split, and the fit at most
1.6 times as long.

``python -m pipeline.bench tree-variants`` writes ``reports/bench/tree-variants.json``.  A
model study, run by hand like the benchmarks; no DVC stage.
"""

from __future__ import annotations

import numpy as np

from pipeline.bench.studies import split_limits, study_inputs
from pipeline.learn.shift import score_split

#: Variant name -> estimator overrides of the configured trees.
VARIANTS: dict[str, dict] = {
    "max_features_0.5": {"max_features": 0.5},      # each split draws from half the features
    "min_samples_leaf_60": {"min_samples_leaf": 60},  # three times the rows a leaf must hold
    "l2_regularization_1.0": {"l2_regularization": 1.0},
}
#: Seeds of the variants that draw random numbers in the fit.
SEEDS = (0, 1)
STOCHASTIC = ("max_features_0.5",)
#: (fit_max, score_min): ``None`` is the train stage's (``conf/train``), then a wider split.
SPLITS: tuple = (None, (0.45, 0.65))


def run() -> dict:
    inp = study_inputs("hgb")
    out: dict = {}
    for key, fit_max, score_min in split_limits(inp.cfg, SPLITS):
        out[key] = {}
        for name, overrides in {"configured": {}, **VARIANTS}.items():
            runs = []
            for seed in (SEEDS if name in STOCHASTIC else (None,)):
                extra = {} if seed is None else {"random_state": seed}
                estimator = dict(inp.cfg["model"]["estimator"], **overrides, **extra)
                model = dict(inp.cfg["model"], estimator=estimator)
                res = score_split(model, inp.table, inp.ranking, fit_max=fit_max, score_min=score_min,
                                  ranges=inp.ranges)
                runs.append(dict(res, seed=seed))
                print(f"{key} {name} seed {seed}: macro-F1 {res['macro_f1']:.4f} "
                      f"({res['fit_rows']} fit, {res['score_rows']} scored, {res['seconds']:.0f} s)", flush=True)
            out[key][name] = {"macro_f1": float(np.mean([r["macro_f1"] for r in runs])),
                              "seconds": float(np.mean([r["seconds"] for r in runs])), "runs": runs}
    out["gain_over_configured"] = {
        name: {key: out[key][name]["macro_f1"] - out[key]["configured"]["macro_f1"]
               for key in out if key != "gain_over_configured"}
        for name in VARIANTS}
    return out
