"""The nuisance split as a design study: the configured trees against the choices they replaced.

:mod:`pipeline.learn.shift` fits a model on the light, cool training runs and scores it on
the heavy, hot ones, a hold-out inside training that lies beyond the fit rows where the
simulated hold-out lies beyond training, so a choice is measured without looking at the
hold-out.  The ``train`` stage reports that score for every model.  This study scores the
configured trees (``model=hgb``) and, for each design choice in :data:`ALTERNATIVES`, the
same trees without it, on the configured split and on a wider one (:data:`SPLITS`): the
mode slots (:mod:`pipeline.learn.modes`) and the smaller, slower-learning trees (README,
issue 8).

``python -m pipeline.bench nuisance-split`` writes ``reports/bench/nuisance-split.json``.  A
model study rather than a speed benchmark; it lives with the benchmarks because, like them,
it is run by hand and is no DVC stage.
"""

from __future__ import annotations

from pipeline.bench.studies import split_limits, study_inputs
from pipeline.learn.shift import score_split


#: Estimator overrides, each undoing one design choice of ``conf/model/hgb.yaml``.
ALTERNATIVES: dict[str, dict] = {
    "without_modes": {"modes": None},
    "trees_31_leaves_lr_0.1_x300": {"max_leaf_nodes": 31, "learning_rate": 0.1, "max_iter": 300},
}

#: (fit_max, score_min) pairs: ``None`` is the train stage's (``conf/train``), then a wider split.
SPLITS: tuple = (None, (0.45, 0.65))


def run() -> dict:
    inp = study_inputs("hgb")
    out = {}
    for key, fit_max, score_min in split_limits(inp.cfg, SPLITS):
        out[key] = {}
        for name, overrides in {"configured": {}, **ALTERNATIVES}.items():
            model = dict(inp.cfg["model"], estimator=dict(inp.cfg["model"]["estimator"], **overrides))
            res = score_split(model, inp.table, inp.ranking, fit_max=fit_max, score_min=score_min,
                              ranges=inp.ranges)
            out[key][name] = res
            print(f"{key} {name}: macro-F1 {res['macro_f1']:.3f} on {res['score_rows']} heavy, hot runs "
                  f"(fitted on {res['fit_rows']}, {res['seconds']:.0f} s)")
    return out
