"""The front-end study: what the SVM and the MLP gain from the trees' feature preparation.

The trees read the features through :func:`pipeline.learn.prep.prep_steps` (physics
normaliser, mode slots, corner contrasts); the SVM and the MLP used to read them raw, and
this study is why they no longer do (``conf/model/svm.yaml``, ``mlp.yaml``).  It scores
each on the nuisance split (:mod:`pipeline.learn.shift`, a hold-out
inside training beyond its build-up and heat, so the simulated hold-out is never looked
at) with the front ends of :data:`FRONT_ENDS`, on the train stage's split and a wider one.
The MLP is scored over :data:`MLP_SEEDS`, since one network's score moves with its seed,
and the configured model (``conf/model/mlp.yaml``, an ensemble) once more as it ships.
The SVM is fitted with the hyper-parameters its full search chose (:data:`SVM_PARAMS`).

``python -m pipeline.bench front-ends`` writes ``reports/bench/front-ends.json`` (21 min
on 2 cores beside a test run).  A model study, run by hand like the benchmarks; no DVC stage.
"""

from __future__ import annotations

import numpy as np

from pipeline.bench.studies import split_limits, study_inputs
from pipeline.learn.shift import score_split

#: Front end name -> estimator overrides; ``{cs}`` values come from conf/model/corner_state.
FRONT_ENDS: dict[str, dict] = {
    "raw": {"physics": None, "modes": None, "contrasts": False},
    "contrasts": {"physics": None, "modes": None, "contrasts": True},
    "physics+contrasts": {"physics": "{cs}", "modes": None, "contrasts": True},
    "physics+modes+contrasts": {"physics": "{cs}", "modes": "{cs}", "contrasts": True},
}
MLP_SEEDS = (0, 1, 2)
#: What the SVM's grid search chose on the full training set (reports/metrics/train_svm.json).
SVM_PARAMS = {"clf__estimator__C": 10.0, "clf__estimator__gamma": "scale", "select__k_features": None}
#: (fit_max, score_min): ``None`` is the train stage's (``conf/train``), then a wider split.
SPLITS: tuple = (None, (0.45, 0.65))


def _estimator(model: dict, overrides: dict, **extra) -> dict:
    cs = model["corner_state"]
    est = dict(model["estimator"], **extra)
    for key, value in overrides.items():
        est[key] = cs[key] if value == "{cs}" else value
    return dict(model, estimator=est)


def run() -> dict:
    out: dict = {}
    for which in ("mlp", "svm"):
        inp = study_inputs(which)
        single = {"n_members": 1} if which == "mlp" else {}
        seeds = MLP_SEEDS if which == "mlp" else (None,)
        params = SVM_PARAMS if which == "svm" else None
        cases = {name: (ov, single) for name, ov in FRONT_ENDS.items()}
        if which == "mlp":
            cases["configured"] = ({}, {})
        for key, fit_max, score_min in split_limits(inp.cfg, SPLITS):
            for name, (ov, extra) in cases.items():
                scores = []
                for seed in (seeds if name != "configured" else (None,)):
                    seeded = dict(extra, random_state=seed) if seed is not None else extra
                    model = _estimator(inp.cfg["model"], ov, **seeded)
                    res = score_split(model, inp.table, inp.ranking, fit_max=fit_max, score_min=score_min,
                                      ranges=inp.ranges, params=params)
                    scores.append(res["macro_f1"])
                row = {"macro_f1": scores, "mean": float(np.mean(scores)), "score_rows": res["score_rows"]}
                out.setdefault(which, {}).setdefault(key, {})[name] = row
                print(f"{which} {key} {name}: macro-F1 {row['mean']:.3f} "
                      f"({', '.join(f'{s:.3f}' for s in scores)}) on {res['score_rows']} heavy, hot runs")
    return out
