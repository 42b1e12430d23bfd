"""The SVM fault locator and the grouped hyper-parameter search shared by all models."""

from __future__ import annotations

import inspect
from collections.abc import Mapping, Sequence

import numpy as np
from sklearn.calibration import CalibratedClassifierCV
from sklearn.impute import SimpleImputer
from sklearn.model_selection import GridSearchCV, StratifiedGroupKFold, StratifiedKFold
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import QuantileTransformer, StandardScaler
from sklearn.svm import SVC

from pipeline.learn.prep import prep_steps
from pipeline.learn.select import RankedFeatureSelector


def make_svm(
    k_features: int | None = 20,
    ranking=None,
    C: float = 10.0,
    gamma: float | str = "scale",
    kernel: str = "rbf",
    class_weight: str | None = "balanced",
    calibration_method: str = "temperature",
    calibration_cv: int = 3,
    random_state: int | None = 0,
    physics: Mapping | bool | None = None,
    scaler: str = "standard",
    modes: Mapping | bool | None = None,
    contrasts: bool | Sequence[str] = False,
) -> Pipeline:
    """SVM fault locator: (physics, modes, contrasts) -> select -> impute -> scale -> calibrated SVC.

    Parameters
    ----------
    k_features : int or None, default 20
        Features kept from ``ranking`` (or by F-test when no ranking); ``None`` keeps
        all of them.
    ranking : pandas.DataFrame, sequence of str or None, default None
        Sensitivity ranking (``feature``/``score``/``rank``), best first.
    C, gamma, kernel, class_weight
        Passed to :class:`sklearn.svm.SVC`.
    calibration_method : {"temperature", "sigmoid", "isotonic"}, default "temperature"
        Probability calibration of :class:`sklearn.calibration.CalibratedClassifierCV`.
    calibration_cv : int, default 3
        Internal folds of the calibration (``ensemble=False``: one SVC refit on all data).
    random_state : int or None, default 0
        Seed of the SVC.
    physics : mapping, bool or None, default None
        :class:`~pipeline.learn.physics.PhysicsNormaliser` keyword arguments: take mass,
        temperature and weight setting out of the features first.  ``None``: raw features.
    scaler : {"standard", "quantile"}, default "standard"
        Standardisation, or a normal-output quantile map (robust to heavy tails).
    modes : mapping, bool or None, default None
        :class:`~pipeline.learn.modes.ModeBands` keyword arguments (needs ``physics``).
    contrasts : bool or sequence of str, default False
        Append the :class:`~pipeline.learn.contrasts.CornerContrasts` columns (kept on top
        of the ``k_features``, like every derived column).

    Returns
    -------
    sklearn.pipeline.Pipeline
        Steps (``physics``, ``modes``, ``contrasts``), ``select``, ``impute``, ``scale``, ``clf``; grid keys are e.g.
        ``select__k_features`` and ``clf__estimator__C`` (:func:`expand_grid` maps the
        short names ``k_features``, ``C``, ``gamma``).
    """
    svc = SVC(
        C=C, gamma=gamma, kernel=kernel, class_weight=class_weight, random_state=random_state
    )
    clf = CalibratedClassifierCV(
        svc, method=calibration_method, cv=calibration_cv, ensemble=False
    )
    if scaler == "standard":
        scale = StandardScaler()
    elif scaler == "quantile":
        scale = QuantileTransformer(output_distribution="normal", n_quantiles=200, random_state=random_state)
    else:
        raise ValueError(f"scaler must be 'standard' or 'quantile', got {scaler!r}")
    return Pipeline(
        [
            *prep_steps(physics, modes, contrasts),
            ("select", RankedFeatureSelector(ranking=ranking, k_features=k_features)),
            ("impute", SimpleImputer(strategy="median", keep_empty_features=True)),
            ("scale", scale),
            ("clf", clf),
        ]
    )


def expand_grid(estimator, grid: Mapping) -> dict[str, list]:
    """Map short hyper-parameter names onto the estimator's nested parameter keys.

    Parameters
    ----------
    estimator : sklearn estimator
        Usually a :class:`~sklearn.pipeline.Pipeline`.
    grid : mapping of str to list
        Keys either full (``clf__estimator__C``) or short (``C``, ``k_features``); a
        short key must end exactly one nested key.

    Returns
    -------
    dict of str to list
    """
    params = estimator.get_params(deep=True)
    out: dict[str, list] = {}
    for key, values in grid.items():
        values = [None if v == "null" else v for v in _as_list(values)]
        if key in params:
            out[key] = values
            continue
        hits = [p for p in params if p.endswith("__" + key)]
        if len(hits) != 1:
            what = "no" if not hits else f"ambiguous ({hits})"
            raise ValueError(f"grid key {key!r} matches {what} parameter of the estimator")
        out[hits[0]] = values
    return out


def _as_list(values) -> list:
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        return [values]
    return [_plain(v) for v in values]


def _plain(v):
    """OmegaConf containers in a grid -> plain Python (lists stay hashable-free)."""
    try:
        from omegaconf import DictConfig, ListConfig, OmegaConf

        if isinstance(v, (DictConfig, ListConfig)):
            return OmegaConf.to_container(v, resolve=True)
    except ImportError:  # pragma: no cover
        pass
    return v


def make_cv(y, groups=None, n_splits: int = 4, random_state: int | None = 0):
    """Grouped, stratified folds: no scenario (group) is in both train and test.

    Parameters
    ----------
    y : array-like
        Labels (stratification).
    groups : array-like or None
        Scenario ids; ``None`` gives plain stratified folds.
    n_splits : int, default 4
        Requested folds; reduced to the number of groups (or of the rarest class when
        ungrouped) when there are fewer.
    random_state : int or None, default 0

    Returns
    -------
    sklearn cross-validator
    """
    y = np.asarray(y)
    if groups is None:
        _, counts = np.unique(y, return_counts=True)
        n = int(min(n_splits, counts.min()))
        if n < 2:
            raise ValueError("cross-validation needs at least 2 samples of every class")
        return StratifiedKFold(n_splits=n, shuffle=True, random_state=random_state)
    n_groups = len(np.unique(np.asarray(groups)))
    n = int(min(n_splits, n_groups))
    if n < 2:
        raise ValueError(f"grouped cross-validation needs at least 2 groups, got {n_groups}")
    return StratifiedGroupKFold(n_splits=n, shuffle=True, random_state=random_state)


def group_fit_params(estimator, groups, mass_change=None) -> dict:
    """Per-row side information for the steps whose ``fit`` takes it.

    ``<last step>__groups`` when the final estimator's ``fit`` takes ``groups`` (the MLP's
    grouped validation split); ``<step>__mass_change`` for every step whose ``fit`` takes
    ``mass_change`` (the physics normaliser's mass line).  Per-row arrays, so grid search
    and ``cross_val_predict`` slice them with the folds.
    """
    steps = list(estimator.steps) if hasattr(estimator, "steps") else [("", estimator)]
    out: dict = {}

    def key(name, param):
        return f"{name}__{param}" if name else param

    name, last = steps[-1]
    if groups is not None and "groups" in inspect.signature(last.fit).parameters:
        out[key(name, "groups")] = np.asarray(groups)
    if mass_change is not None:
        for name, step in steps:
            if hasattr(step, "fit") and "mass_change" in inspect.signature(step.fit).parameters:
                out[key(name, "mass_change")] = np.asarray(mass_change, dtype=float)
    return out


def search(
    pipe,
    X,
    y,
    groups=None,
    grid: Mapping | None = None,
    cv: int = 4,
    scoring: str = "f1_macro",
    n_jobs: int | None = None,
    random_state: int | None = 0,
    mass_change=None,
    refit: bool = True,
) -> GridSearchCV:
    """Grid search with grouped CV; refits the best model on all of ``X`` unless ``refit=False``.

    Parameters
    ----------
    pipe : sklearn estimator
        E.g. :func:`make_svm`'s pipeline or :func:`pipeline.learn.mlp.make_mlp`'s.
    X : pandas.DataFrame
        Feature columns only.
    y : array-like of str
        ``fault_corner`` labels.
    groups : array-like, optional
        Scenario ids (no scenario leaks between folds).
    grid : mapping, optional
        Short or full parameter names to candidate lists (:func:`expand_grid`);
        empty/None evaluates ``pipe`` as is.
    cv : int, default 4
        Number of folds (see :func:`make_cv`).
    scoring : str, default "f1_macro"
    n_jobs : int or None
    random_state : int or None, default 0
        Fold shuffling seed.
    mass_change : array-like, optional
        Training runs' known mass change, for a physics normaliser step.
    refit : bool, default True
        ``False`` when the caller refits the chosen parameters on other rows itself: the
        search then has no ``best_estimator_`` (``best_params_`` remains, for one scoring
        metric as here).

    Returns
    -------
    sklearn.model_selection.GridSearchCV
        Fitted; ``best_params_``, ``cv_results_`` and (``refit=True``) ``best_estimator_``.
    """
    y = np.asarray(y)
    folds = make_cv(y, groups, n_splits=cv, random_state=random_state)
    param_grid = (expand_grid(pipe, grid) if grid else None) or [{}]
    gs = GridSearchCV(
        pipe, param_grid, scoring=scoring, cv=folds, n_jobs=n_jobs, refit=refit,
        error_score="raise",
    )
    gs.fit(X, y, groups=groups, **group_fit_params(pipe, groups, mass_change))
    return gs


def cv_summary(gs: GridSearchCV) -> dict:
    """Best parameters and the mean/std CV score of a fitted search, JSON-ready."""
    i = int(gs.best_index_)
    res = gs.cv_results_
    return {
        "best_params": {k: _jsonable(v) for k, v in gs.best_params_.items()},
        "cv_score_mean": float(res["mean_test_score"][i]),
        "cv_score_std": float(res["std_test_score"][i]),
        "n_splits": int(gs.n_splits_),
        "n_candidates": int(len(res["params"])),
        "scoring": str(gs.scoring),
    }


def _jsonable(v):
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, (str, int, float, bool)) or v is None:
        return v
    return str(v)
