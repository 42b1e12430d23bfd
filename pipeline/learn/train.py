"""From a Hydra ``model`` node and a feature table to a fitted, cross-validated model.

The ``train`` stage calls :func:`fit_model`; the pieces (``from_config``,
``grouped_cv_predict``) are usable on their own.
"""

from __future__ import annotations

import inspect
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from sklearn.base import clone
from sklearn.exceptions import ConvergenceWarning
from sklearn.model_selection import cross_val_predict

from pipeline.learn.evaluate import align_proba, metrics
from pipeline.learn.features import GROUP, LABEL, validate_training_table
from pipeline.learn.svm import cv_summary, group_fit_params, make_cv, search
from pipeline.names import FAULT_CLASSES

MASS_CHANGE = "mass_change"   # simulator column: relative mass change of the run


def _container(cfg) -> dict:
    try:
        from omegaconf import DictConfig, OmegaConf

        if isinstance(cfg, DictConfig):
            return OmegaConf.to_container(cfg, resolve=True)
    except ImportError:  # pragma: no cover
        pass
    return dict(cfg)


def from_config(model_cfg, ranking=None):
    """Build the estimator of a ``conf/model/*.yaml`` node.

    Parameters
    ----------
    model_cfg : DictConfig or mapping
        A node with ``estimator`` (``_target_`` plus hyper-parameters) and optional
        ``search``.
    ranking : pandas.DataFrame, sequence of str or None
        Sensitivity ranking, passed to factories that take ``ranking``.

    Returns
    -------
    estimator : sklearn estimator (unfitted)
    search : dict
        The ``search`` node as plain Python (``{}`` when absent).
    """
    import hydra.utils

    cfg = _container(model_cfg)
    if "estimator" not in cfg or "_target_" not in cfg["estimator"]:
        raise ValueError("model config needs an 'estimator' node with a '_target_'")
    node = dict(cfg["estimator"])
    target = hydra.utils.get_method(node["_target_"]) if "." in node["_target_"] else None
    kwargs = {}
    if ranking is not None and target is not None:
        if "ranking" in inspect.signature(target).parameters:
            kwargs["ranking"] = ranking
        else:
            warnings.warn(f"{node['_target_']} takes no ranking; ignoring it", UserWarning,
                          stacklevel=2)
    factory = hydra.utils.instantiate(node, _convert_="all", _partial_=True)
    est = factory(**kwargs)
    return est, dict(cfg.get("search") or {})


def grouped_subsample(table: pd.DataFrame, max_rows: int, group: str | None = GROUP,
                      random_state: int = 0) -> pd.DataFrame:
    """At most ``max_rows`` rows of ``table``, whole scenarios drawn at random.

    For the kernel models, whose fit grows as the square of the rows: a scenario's repeats
    stay together, so the grouped CV on the subsample still never splits one.

    Parameters
    ----------
    table : pandas.DataFrame
    max_rows : int
        Row budget (>= 1).
    group : str or None, default "group"
        Scenario column; ``None`` (or absent) draws single rows.
    random_state : int, default 0

    Returns
    -------
    pandas.DataFrame
        ``table`` itself when it fits, else the drawn rows in their original order, with
        their index (so out-of-fold predictions map back onto ``table``).
    """
    if int(max_rows) < 1:
        raise ValueError(f"max_train_rows must be at least 1, got {max_rows}")
    if len(table) <= max_rows:
        return table
    keys = table[group].to_numpy() if group is not None and group in table.columns else np.arange(len(table))
    uniq, sizes = np.unique(keys, return_counts=True)
    order = np.random.default_rng(random_state).permutation(len(uniq))
    fits = np.cumsum(sizes[order]) <= max_rows
    keep = np.isin(keys, uniq[order][fits])
    return table[keep]


@dataclass
class TrainResult:
    """What :func:`fit_model` returns.

    Attributes
    ----------
    estimator : fitted classifier (refit on all rows)
    features : list of str
        Feature columns it was trained on.
    cv : dict
        Grouped-CV metrics (:func:`pipeline.learn.evaluate.metrics` of the out-of-fold
        predictions) plus ``search`` (best params, CV score) when a search ran.
    oof : pandas.DataFrame
        Out-of-fold ``y_true``, ``y_pred`` and ``p_<class>`` per training row.
    n_rows : int
        Rows it was fitted on (fewer than the table's under ``max_train_rows``).
    n_search_rows : int
        Rows the search and the CV metrics ran on (fewer than ``n_rows`` under
        ``max_search_rows``); ``oof`` has one row per each.
    params : dict
        Hyper-parameters the search chose (estimator keys, as ``set_params`` takes them), or
        those passed in as ``params``; ``{}`` when neither.
    """

    estimator: object
    features: list[str]
    cv: dict = field(default_factory=dict)
    oof: pd.DataFrame | None = None
    n_rows: int = 0
    n_search_rows: int = 0
    params: dict = field(default_factory=dict)


def grouped_cv_predict(estimator, X, y, groups=None, cv: int = 4, random_state: int = 0,
                       classes=FAULT_CLASSES, mass_change=None):
    """Out-of-fold predictions and probabilities under grouped, stratified folds.

    ``mass_change`` (per row, optional) reaches a physics normaliser step's ``fit``.

    Returns
    -------
    y_pred : ndarray of str
    proba : ndarray of shape (n, len(classes))
        Columns ``classes``.
    """
    y = np.asarray(y)
    folds = make_cv(y, groups, n_splits=cv, random_state=random_state)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        P = cross_val_predict(clone(estimator), X, y, groups=groups, cv=folds,
                              method="predict_proba",
                              params=group_fit_params(estimator, groups, mass_change) or None)
    model_classes = np.unique(y)
    P = align_proba(P, model_classes, classes)
    pred = np.asarray(classes, dtype=object)[P.argmax(axis=1)]
    return pred, P


def fit_model(
    model_cfg,
    table: pd.DataFrame,
    ranking=None,
    label: str = LABEL,
    group: str | None = GROUP,
    features: list[str] | None = None,
    cv_metrics: bool = True,
    random_state: int = 0,
    params: Mapping | None = None,
) -> TrainResult:
    """Validate the table, search (if enabled) with grouped CV, score out of fold, refit.

    Parameters
    ----------
    model_cfg : DictConfig or mapping
        ``cfg.model`` (``conf/model/svm.yaml`` or ``mlp.yaml``).  An optional
        ``max_train_rows`` caps the rows it is fitted on, and ``max_search_rows`` those of
        them the search and the CV metrics run on (whole scenarios drawn,
        :func:`grouped_subsample`); the final fit then refits the chosen parameters on all
        ``max_train_rows``.
    table : pandas.DataFrame
        Feature table with labels and (optionally) a group column.
    ranking : pandas.DataFrame, optional
        Sensitivity ranking for the feature selection.
    label : str, default "fault_corner"
    group : str or None, default "group"
        Scenario column for grouped CV; ignored (plain stratified CV) when absent.
    features : list of str, optional
        Feature columns; default every column containing a ``.``.
    cv_metrics : bool, default True
        Compute out-of-fold metrics of the chosen configuration (one more CV pass).
    random_state : int, default 0
        Fold seed.
    params : mapping, optional
        Hyper-parameters to fix (estimator keys, e.g. an earlier fit's ``TrainResult.params``)
        instead of searching for them: the configured search is skipped.

    Returns
    -------
    TrainResult

    Raises
    ------
    ValueError
        From :func:`~pipeline.learn.features.validate_training_table`.
    """
    if group is not None and isinstance(table, pd.DataFrame) and group not in table.columns:
        group = None
    feats = validate_training_table(table, label, features=features, group=group)
    node = _container(model_cfg)
    if node.get("max_train_rows") is not None:
        table = grouped_subsample(table, int(node["max_train_rows"]), group, random_state)
    # The search and the CV metrics may run on fewer rows than the final fit (a kernel model's
    # 72 search fits grow as the square of the rows; its one refit can take them all).
    rows = table
    if node.get("max_search_rows") is not None:
        rows = grouped_subsample(table, int(node["max_search_rows"]), group, random_state)

    def arrays(t: pd.DataFrame):
        # Side information for a physics normaliser: the simulator's known mass change.
        # The estimators see a fresh 0..n-1 index whatever rows were drawn; the OOF frame keeps t's.
        return (t.loc[:, feats].reset_index(drop=True), t[label].astype(str).to_numpy(), t[group].to_numpy() if group is not None else None,
                t[MASS_CHANGE].to_numpy(dtype=float) if MASS_CHANGE in t.columns else None)

    X, y, groups, mass = arrays(rows)
    est, spec = from_config(model_cfg, ranking=ranking)
    n_cv = int(spec.get("cv", 4))
    result_cv: dict = {}
    searched = params is None and spec.get("enabled", False) and bool(spec.get("grid"))
    chosen_params = dict(params or {})
    if params:
        est.set_params(**chosen_params)
    if searched:
        gs = search(est, X, y, groups, grid=spec["grid"], cv=n_cv,
                    scoring=spec.get("scoring", "f1_macro"), n_jobs=spec.get("n_jobs"),
                    random_state=random_state, mass_change=mass,
                    refit=rows is table)     # else the final fit below takes every row: one refit, not two
        result_cv["search"] = cv_summary(gs)
        chosen_params = dict(gs.best_params_)
        chosen = clone(est).set_params(**chosen_params)
        if rows is table:
            est = gs.best_estimator_
    else:
        chosen = est
    oof = None
    if cv_metrics:
        pred, P = grouped_cv_predict(chosen, X, y, groups, cv=n_cv, random_state=random_state,
                                     mass_change=mass)
        result_cv.update(metrics(y, pred, P, classes=FAULT_CLASSES))
        oof = pd.DataFrame(P, columns=[f"p_{c}" for c in FAULT_CLASSES], index=rows.index)
        oof.insert(0, "y_pred", pred)
        oof.insert(0, "y_true", y)
    if not searched or rows is not table:          # the search's own refit saw only its rows
        X, y, groups, mass = arrays(table)
        est = clone(chosen).fit(X, y, **group_fit_params(chosen, groups, mass))
    return TrainResult(estimator=est, features=feats, cv=result_cv, oof=oof, n_rows=len(table),
                       n_search_rows=len(rows), params=chosen_params)


def model_params(model_cfg) -> Mapping:
    """Plain-dict copy of a model node, for :func:`pipeline.learn.tracking.log_params`."""
    return _container(model_cfg)
