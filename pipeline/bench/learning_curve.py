"""The trees' learning curve: does another doubling of the simulated runs pay for itself?

The configured trees (``conf/model/hgb.yaml``) score 0.893 macro-F1 on the simulated
hold-out, 0.007 short of issue 8's 0.9.  Twice the runs (41 more minutes of simulation,
~2.5 h for the whole repro) is the lever left.  This study fits the configured trees on a
quarter, a half and all of the fit side of the two nuisance splits
(:mod:`pipeline.learn.shift`), drawing whole scenarios so that no repeat is split from its
siblings, and scores each fit on the same far rows.  The fractions below one are drawn
with :data:`DRAWS` seeds and averaged.

The rule was written before the first figure.  At the last doubling (12 000 -> 24 000
runs) the hold-out gained 0.012 where the configured split gained 0.045, 0.27 of it.  So a
doubling is recommended if the configured split gains at least 0.026 (0.007 / 0.27) from
half to all of its fit rows, and the wider split gains too.

``python -m pipeline.bench learning-curve`` writes ``reports/bench/learning-curve.json``.
A model study, run by hand like the benchmarks; no DVC stage.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from pipeline.bench.studies import split_limits, study_inputs
from pipeline.learn.features import GROUP
from pipeline.learn.shift import score_split, split_masks

#: Shares of the fit side's scenarios each fit keeps.
FRACTIONS = (0.25, 0.5, 1.0)
#: Seeds of the scenario draw for the fractions below one.
DRAWS = (0, 1)
#: (fit_max, score_min): ``None`` is the train stage's (``conf/train``), then a wider split.
SPLITS: tuple = (None, (0.45, 0.65))
#: The configured split's half-to-all gain that recommends a doubling (module docstring).
GAIN_NEEDED = 0.026


def thin_fit_side(table: pd.DataFrame, fit_rows: np.ndarray, fraction: float, seed: int) -> pd.DataFrame:
    """``table`` with the fit side cut to ``fraction`` of its scenarios, the other rows kept.

    Parameters
    ----------
    table : pandas.DataFrame
        Training table with the ``group`` column (one value per scenario).
    fit_rows : ndarray of bool, shape (n,)
        The split's fit side (:func:`pipeline.learn.shift.split_masks`).
    fraction : float
        Share of the fit side's scenarios kept, in (0, 1].
    seed : int
        Seed of the draw.

    Returns
    -------
    pandas.DataFrame
    """
    if not 0 < fraction <= 1:
        raise ValueError(f"fraction must lie in (0, 1], got {fraction}")
    if fraction == 1:
        return table
    groups = np.unique(table.loc[fit_rows, GROUP].to_numpy())
    keep = np.random.default_rng(seed).choice(groups, size=max(1, round(fraction * len(groups))), replace=False)
    drop = fit_rows & ~table[GROUP].isin(keep).to_numpy()
    return table[~drop].reset_index(drop=True)


def run() -> dict:
    inp = study_inputs("hgb")
    out: dict = {}
    for key, fit_max, score_min in split_limits(inp.cfg, SPLITS):
        fit_rows, _ = split_masks(inp.table, fit_max, score_min, inp.ranges)
        out[key] = {}
        for fraction in FRACTIONS:
            runs = []
            for seed in (DRAWS if fraction < 1 else (None,)):
                table = thin_fit_side(inp.table, fit_rows, fraction, 0 if seed is None else seed)
                res = score_split(inp.cfg["model"], table, inp.ranking, fit_max=fit_max, score_min=score_min,
                                  ranges=inp.ranges)
                runs.append(dict(res, draw=seed))
                print(f"{key} fraction {fraction} draw {seed}: macro-F1 {res['macro_f1']:.4f} "
                      f"({res['fit_rows']} fit, {res['score_rows']} scored, {res['seconds']:.0f} s)", flush=True)
            out[key][str(fraction)] = {"macro_f1": float(np.mean([r["macro_f1"] for r in runs])),
                                       "fit_rows": float(np.mean([r["fit_rows"] for r in runs])), "runs": runs}
    gains = {key: out[key]["1.0"]["macro_f1"] - out[key]["0.5"]["macro_f1"] for key in list(out)}
    configured, wider = gains.values()
    out["gain_half_to_all"] = gains
    out["doubling_recommended"] = bool(configured >= GAIN_NEEDED and wider > 0)
    return out
