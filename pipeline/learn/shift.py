"""The nuisance split: a hold-out inside training, beyond the fit rows' build-up and temperatures.

The simulated hold-out lies beyond the training ranges on purpose, so a design choice made
by looking at it would be tuned on it.  This split asks the same question of the training
runs alone.  Each run gets a nuisance score, the mean of its build-up and its two
temperatures scaled to their training ranges (0 at the light, cool end, 1 at the heavy,
hot end); a model is fitted on the runs scoring at most ``fit_max`` and scored on those
scoring at least ``score_min``, which lie beyond everything it saw in the direction the
hold-out lies.  Build-up and temperatures are drawn per scenario and shared by its
repeats, so no scenario straddles the split.

The ``train`` stage reports the score beside the grouped CV (``conf/train``), and
``python -m pipeline.bench nuisance-split`` uses it to compare design choices.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd
from sklearn.metrics import accuracy_score, f1_score

from pipeline.learn.features import LABEL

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


@dataclass(frozen=True)
class SplitFit:
    """A model fitted on the fit side of a nuisance split, and the far rows it is scored on.

    ``result`` is :func:`pipeline.learn.train.fit_model`'s; ``far`` the rows scoring at
    least ``score_min`` (original index); ``split_rows`` the rows on the fit side;
    ``seconds`` the fit's wall time.
    """

    result: object
    far: pd.DataFrame
    split_rows: int
    seconds: float

    def predict(self) -> np.ndarray:
        """The fitted model's classes for :attr:`far`, shape (n_far,)."""
        return self.result.estimator.predict(self.far.loc[:, self.result.features])

    def predict_proba(self, classes) -> np.ndarray:
        """Probabilities for :attr:`far` in the order of ``classes``, shape (n_far, len(classes))."""
        from pipeline.learn.evaluate import align_proba

        est = self.result.estimator
        return align_proba(est.predict_proba(self.far.loc[:, self.result.features]), est.classes_, classes)


def fit_split(model_cfg, table: pd.DataFrame, ranking=None, fit_max: float = 0.55,
              score_min: float = 0.75, ranges: Mapping[str, tuple[float, float]] = NUISANCE_RANGES,
              features: list[str] | None = None, label: str = LABEL, random_state: int = 0,
              params: Mapping | None = None) -> SplitFit:
    """Fit ``model_cfg`` on the light, cool rows; the parameters are :func:`score_split`'s.

    The studies that need more than the split's two scores (probabilities, a vote) start
    here; :func:`score_split` is this and the scores.

    Returns
    -------
    SplitFit

    Raises
    ------
    ValueError
        When either side of the split is empty, or from the table validation.
    """
    from pipeline.learn.train import fit_model

    fit_rows, score_rows = split_masks(table, fit_max, score_min, ranges)
    if not fit_rows.any() or not score_rows.any():
        raise ValueError(f"the nuisance split (fit <= {fit_max}, score >= {score_min}) leaves "
                         f"{int(fit_rows.sum())} rows to fit and {int(score_rows.sum())} to score")
    t0 = time.perf_counter()
    res = fit_model(model_cfg, table[fit_rows].reset_index(drop=True), ranking=ranking, label=label,
                    features=features, cv_metrics=False, random_state=random_state, params=params)
    return SplitFit(result=res, far=table[score_rows], split_rows=int(fit_rows.sum()),
                    seconds=time.perf_counter() - t0)


def scores(truth, pred) -> dict:
    """``accuracy`` and ``macro_f1`` of ``pred`` against ``truth`` (array-likes of str)."""
    return {"accuracy": float(accuracy_score(truth, pred)), "macro_f1": float(f1_score(truth, pred, average="macro"))}


def score_split(model_cfg, table: pd.DataFrame, ranking=None, fit_max: float = 0.55,
                score_min: float = 0.75, ranges: Mapping[str, tuple[float, float]] = NUISANCE_RANGES,
                features: list[str] | None = None, label: str = LABEL, random_state: int = 0,
                params: Mapping | None = None) -> dict:
    """Fit ``model_cfg`` on the light, cool rows and score it on the heavy, hot ones.

    Parameters
    ----------
    model_cfg : DictConfig or mapping
        A ``conf/model/*.yaml`` node, as :func:`pipeline.learn.train.fit_model` takes it.
    table : pandas.DataFrame
        Training table with labels and the ``ranges`` columns.
    ranking : pandas.DataFrame, optional
        Sensitivity ranking for the feature selection.
    fit_max, score_min : float
        Nuisance-score limits of the fit and the scored rows (``fit_max < score_min``).
    ranges : mapping of str to (float, float)
        See :func:`nuisance_score`; :func:`training_ranges` reads them from the config.
    features : list of str, optional
        Candidate feature columns (default: :func:`pipeline.learn.train.fit_model`'s).
    label : str, default "fault_corner"
    random_state : int, default 0
    params : mapping, optional
        Hyper-parameters to fit with instead of running the configured search (the ``train``
        stage passes those its full fit chose, so the split scores the shipped configuration
        without searching again).

    Returns
    -------
    dict
        ``fit_rows`` (rows the model was fitted on: fewer than ``split_rows`` under the
        model's ``max_train_rows``), ``split_rows`` (rows on the fit side of the split),
        ``score_rows``, ``accuracy``, ``macro_f1`` and ``seconds``.

    Raises
    ------
    ValueError
        When either side of the split is empty, or from the table validation.
    """
    fit = fit_split(model_cfg, table, ranking=ranking, fit_max=fit_max, score_min=score_min, ranges=ranges,
                    features=features, label=label, random_state=random_state, params=params)
    truth = fit.far[label].astype(str).to_numpy()
    return {"fit_rows": int(fit.result.n_rows), "split_rows": fit.split_rows, "score_rows": len(fit.far),
            **scores(truth, fit.predict()), "seconds": fit.seconds}
