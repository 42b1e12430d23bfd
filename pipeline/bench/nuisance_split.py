"""A hold-out inside training: fit on the light, cool runs, score on the heavy, hot ones.

The simulated hold-out is beyond the training ranges on purpose, so a design choice made
by looking at it would be tuned on it.  This study asks the same question of the training
runs alone.  Each run gets a nuisance score, the mean of its build-up and its two
temperatures scaled to their training ranges (0 at the light, cool end, 1 at the heavy,
hot end); a model is fitted on the runs scoring at most ``fit_max`` and scored (macro-F1)
on those scoring at least ``score_min``, which lie beyond everything it saw in the
direction the hold-out lies.  The build-up and the temperatures are shared by a scenario's
repeats, so no scenario straddles the split.

``python -m pipeline.bench nuisance-split`` scores the configured trees (``model=hgb``)
with and without the mode slots (:mod:`pipeline.learn.modes`), the choice it was written
for (README, issue 8: 0.748 without, 0.784 with).  A model study rather than a speed
benchmark; it lives with the benchmarks because, like them, it is run by hand and is no
DVC stage.
"""

from __future__ import annotations

import time
from collections.abc import Mapping

import numpy as np
import pandas as pd
from sklearn.metrics import f1_score

#: Column -> (light/cool end, heavy/hot end) of the default training ranges.
NUISANCE_RANGES: dict[str, tuple[float, float]] = {
    "mass_change": (0.0, 0.15),
    "iso_temp_c": (10.0, 40.0),
    "motor_temp_c": (10.0, 40.0),
}


def nuisance_score(table: pd.DataFrame, ranges: Mapping[str, tuple[float, float]] = NUISANCE_RANGES) -> np.ndarray:
    """Mean of each nuisance scaled to its range, per row, shape (n,).

    Parameters
    ----------
    table : pandas.DataFrame
        Run table with the ``ranges`` columns.
    ranges : mapping of str to (float, float)
        Column -> (value scored 0, value scored 1).

    Returns
    -------
    ndarray of float
    """
    absent = [c for c in ranges if c not in table.columns]
    if absent:
        raise ValueError(f"the nuisance score needs columns {absent}, absent from the run table")
    parts = []
    for col, (lo, hi) in ranges.items():
        if not hi > lo:
            raise ValueError(f"nuisance range of {col!r} must rise, got ({lo}, {hi})")
        parts.append((table[col].to_numpy(dtype=float) - lo) / (hi - lo))
    return np.mean(parts, axis=0)


def split_masks(table: pd.DataFrame, fit_max: float = 0.55, score_min: float = 0.75,
                ranges: Mapping[str, tuple[float, float]] = NUISANCE_RANGES) -> tuple[np.ndarray, np.ndarray]:
    """Rows to fit on (score <= ``fit_max``) and rows to score on (score >= ``score_min``)."""
    if not fit_max < score_min:
        raise ValueError(f"fit_max ({fit_max}) must lie below score_min ({score_min}): the split needs a gap")
    s = nuisance_score(table, ranges)
    return s <= fit_max, s >= score_min


def training_ranges(scenarios: Mapping) -> dict[str, tuple[float, float]]:
    """The :data:`NUISANCE_RANGES` columns' ranges as the composed ``scenarios`` config sets them."""
    n = scenarios["nuisance"]
    return {"mass_change": (float(n["mass"]["change"]["min"]), float(n["mass"]["change"]["max"])),
            "iso_temp_c": (float(n["isolator_temperature"]["celsius"]["min"]),
                           float(n["isolator_temperature"]["celsius"]["max"])),
            "motor_temp_c": (float(n["motor_temperature"]["celsius"]["min"]),
                             float(n["motor_temperature"]["celsius"]["max"]))}


def score_split(model_cfg, table: pd.DataFrame, ranking=None, fit_max: float = 0.55,
                score_min: float = 0.75, ranges: Mapping[str, tuple[float, float]] = NUISANCE_RANGES) -> dict:
    """Fit ``model_cfg`` on the light, cool rows and return its macro-F1 on the heavy, hot ones."""
    from pipeline.learn.train import fit_model

    fit_rows, score_rows = split_masks(table, fit_max, score_min, ranges)
    t0 = time.perf_counter()
    res = fit_model(model_cfg, table[fit_rows].reset_index(drop=True), ranking=ranking, cv_metrics=False)
    far = table[score_rows]
    pred = res.estimator.predict(far.loc[:, res.features])
    return {"fit_rows": int(fit_rows.sum()), "score_rows": int(score_rows.sum()),
            "macro_f1": float(f1_score(far["fault_corner"].astype(str), pred, average="macro")),
            "seconds": time.perf_counter() - t0}


def run() -> dict:
    from pipeline.config import compose, to_dict
    from pipeline.paths import resolve
    from pipeline.stages.train import load_ranking, training_rows

    cfg = to_dict(compose(["model=hgb"]))
    table = training_rows(resolve(cfg["paths"]["features"]))
    ranking = load_ranking(resolve(cfg["paths"]["reports"]))
    out = {}
    for name, modes in (("with_modes", cfg["model"]["estimator"].get("modes")), ("without_modes", None)):
        model = dict(cfg["model"], estimator=dict(cfg["model"]["estimator"], modes=modes))
        out[name] = score_split(model, table, ranking, ranges=training_ranges(cfg["scenarios"]))
        print(f"{name}: macro-F1 {out[name]['macro_f1']:.3f} on {out[name]['score_rows']} heavy, hot runs "
              f"(fitted on {out[name]['fit_rows']}, {out[name]['seconds']:.0f} s)")
    return out
