"""The soft-vote study: the trees' and the network's probabilities averaged, on the nuisance split.

The HGB scores 0.893 macro-F1 on the simulated hold-out, short of issue 8's 0.9; the MLP
0.801.  They share the front end (normaliser, mode slots, contrasts) but not the learner,
so their errors may differ.  This study fits both on the fit side of the train stage's
nuisance split and a wider one (:mod:`pipeline.learn.shift`, so the simulated hold-out is
not looked at) and scores ``(1 - w) P_hgb + w P_mlp`` for each MLP weight in
:data:`WEIGHTS` (``w = 0`` is the trees alone).  The adoption rule was written before the
first figure: the best ``w > 0`` is adopted if its mean gain over the two splits is at
least 0.01 and it gains on each split.

``python -m pipeline.bench soft-vote`` writes ``reports/bench/soft-vote.json``.  A model
study, run by hand like the benchmarks; no DVC stage.
"""

from __future__ import annotations

import numpy as np

from pipeline.bench.studies import split_limits, study_inputs
from pipeline.learn.features import LABEL
from pipeline.learn.shift import fit_split, scores
from pipeline.names import FAULT_CLASSES

#: MLP shares of the averaged probabilities; 0 is the trees alone.
WEIGHTS = (0.0, 0.25, 0.5)
#: (fit_max, score_min): ``None`` is the train stage's (``conf/train``), then a wider split.
SPLITS: tuple = (None, (0.45, 0.65))


def run() -> dict:
    from pipeline.config import compose, to_dict

    inp = study_inputs("hgb")
    mlp_cfg = to_dict(compose(["model=mlp"]))["model"]
    out: dict = {}
    for key, fit_max, score_min in split_limits(inp.cfg, SPLITS):
        hgb = fit_split(inp.cfg["model"], inp.table, ranking=inp.ranking, fit_max=fit_max, score_min=score_min,
                        ranges=inp.ranges)
        mlp = fit_split(mlp_cfg, inp.table, ranking=inp.ranking, fit_max=fit_max, score_min=score_min,
                        ranges=inp.ranges)
        truth = hgb.far[LABEL].astype(str).to_numpy()
        P_hgb, P_mlp = hgb.predict_proba(FAULT_CLASSES), mlp.predict_proba(FAULT_CLASSES)
        out[key] = {"fit_rows": hgb.split_rows, "score_rows": len(hgb.far),
                    "seconds": {"hgb": hgb.seconds, "mlp": mlp.seconds}, "weights": {}}
        out[key]["mlp_alone"] = scores(truth, np.asarray(FAULT_CLASSES)[P_mlp.argmax(axis=1)])
        for w in WEIGHTS:
            pred = np.asarray(FAULT_CLASSES)[((1 - w) * P_hgb + w * P_mlp).argmax(axis=1)]
            out[key]["weights"][str(w)] = scores(truth, pred)
            print(f"{key} w_mlp {w}: macro-F1 {out[key]['weights'][str(w)]['macro_f1']:.4f}", flush=True)
    keys = [k for k in out]
    out["gain_over_trees"] = {str(w): {k: out[k]["weights"][str(w)]["macro_f1"] - out[k]["weights"]["0.0"]["macro_f1"]
                                       for k in keys} for w in WEIGHTS if w > 0}
    return out
