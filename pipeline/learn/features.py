"""Which columns of a feature table are features, and is the table fit to train on.

A feature table has one row per run or test.  Feature columns are named
``<phase>.<signal>.<feature>`` (they contain a ``.``); everything else is metadata
(``fault_corner``, ``dk_F1R`` ... ``dk_F2L``, ``group``, ``static_compression_*`` ...).
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Sequence

import numpy as np
import pandas as pd

from pipeline.names import FAULT_CLASSES

LABEL = "fault_corner"
GROUP = "group"


def feature_columns(df: pd.DataFrame) -> list[str]:
    """Feature columns of a feature table, in table order.

    Parameters
    ----------
    df : pandas.DataFrame
        A feature table.

    Returns
    -------
    list of str
        Every column whose name contains a ``.`` (``stop.pitch_R.peak2.mag``).
    """
    return [c for c in df.columns if isinstance(c, str) and "." in c]


def nan_share(table: pd.DataFrame, columns: Iterable[str]) -> pd.Series:
    """Share of ``columns`` that is NaN in each row of ``table``, shape (n,).

    Columns absent from ``table`` are left out; with none present the share is 0.  Only
    the named columns count: campaign metadata flattens to dotted names too
    (``temperatures.F1R``), and those, mostly present, would dilute the share.
    """
    cols = [c for c in columns if c in table.columns]
    if not cols:
        return pd.Series(0.0, index=table.index)
    return table[cols].isna().mean(axis=1)


def ranking_order(ranking) -> list[str]:
    """Feature names of a sensitivity ranking, best first.

    Parameters
    ----------
    ranking : pandas.DataFrame, pandas.Series, sequence of str or None
        A DataFrame with a ``feature`` column (sorted by ``rank`` ascending when present,
        else by ``score`` descending, else kept in row order), a Series of names, or a
        sequence of names already in rank order.

    Returns
    -------
    list of str
        Feature names, best first, duplicates removed.
    """
    if ranking is None:
        return []
    if isinstance(ranking, pd.DataFrame):
        if "feature" not in ranking.columns:
            raise ValueError(
                "sensitivity ranking needs a 'feature' column; got columns "
                f"{list(ranking.columns)}"
            )
        if "rank" in ranking.columns:
            ranking = ranking.sort_values("rank", kind="stable")
        elif "score" in ranking.columns:
            ranking = ranking.sort_values("score", ascending=False, kind="stable")
        names = ranking["feature"].tolist()
    elif isinstance(ranking, str):
        raise TypeError("ranking must be a table or a sequence of feature names, not a str")
    else:
        names = list(ranking)
    return list(dict.fromkeys(str(n) for n in names))


def select_by_ranking(
    columns: Sequence[str], ranking, k: int | None
) -> list[str]:
    """The ``k`` best-ranked features that are present in ``columns``.

    Parameters
    ----------
    columns : sequence of str
        Available feature columns.
    ranking : pandas.DataFrame, sequence of str or None
        Sensitivity ranking (see :func:`ranking_order`).  ``None`` keeps ``columns``.
    k : int or None
        How many to keep; ``None`` keeps every ranked feature that is available.

    Returns
    -------
    list of str
        Selected names, best first.  Ranked names absent from ``columns`` are skipped;
        when fewer than ``k`` remain, all of them are returned (with a warning).
    """
    if k is not None and int(k) < 1:
        raise ValueError(f"k must be a positive integer or None, got {k!r}")
    available = list(columns)
    if ranking is None:
        return available if k is None else available[: int(k)]
    present = set(available)
    order = [f for f in ranking_order(ranking) if f in present]
    if not order:
        raise ValueError(
            "none of the ranked features is among the table's feature columns "
            f"({len(available)} columns, e.g. {available[:3]})"
        )
    if k is None:
        return order
    if len(order) < int(k):
        warnings.warn(
            f"only {len(order)} ranked features are available, fewer than k={k}",
            UserWarning,
            stacklevel=2,
        )
    return order[: int(k)]


def validate_training_table(
    df: pd.DataFrame,
    label: str = LABEL,
    *,
    features: Iterable[str] | None = None,
    allowed: Iterable[str] | None = FAULT_CLASSES,
    group: str | None = None,
    drop_empty: bool = True,
) -> list[str]:
    """Check that a feature table can be trained on; return its usable feature columns.

    Parameters
    ----------
    df : pandas.DataFrame
        One row per run/test, features plus metadata.
    label : str, default "fault_corner"
        Label column.
    features : iterable of str, optional
        Feature columns to use; default :func:`feature_columns`.
    allowed : iterable of str or None, default FAULT_CLASSES
        Labels that are allowed; ``None`` allows any.
    group : str, optional
        Group column that must exist and be complete (grouped CV).
    drop_empty : bool, default True
        Leave out feature columns that are NaN in every row (with a warning naming
        them) instead of refusing the table.

    Returns
    -------
    list of str
        Feature columns to train on.

    Raises
    ------
    TypeError
        ``df`` is not a DataFrame.
    ValueError
        The table is empty, has no label column, unlabelled rows, unknown labels, a
        single class, no feature columns, non-numeric features, features that are NaN
        everywhere, or a missing/incomplete group column.
    """
    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"expected a pandas DataFrame feature table, got {type(df).__name__}")
    if len(df) == 0:
        raise ValueError("feature table is empty: nothing to train on")
    if label not in df.columns:
        meta = [c for c in df.columns if c not in feature_columns(df)]
        raise ValueError(
            f"feature table has no label column {label!r}; training needs labelled rows "
            f"(metadata columns present: {meta})"
        )
    y = df[label]
    missing = int(y.isna().sum())
    if missing:
        raise ValueError(
            f"{missing} of {len(df)} rows have no {label!r} label; drop or label them "
            "before training"
        )
    if allowed is not None:
        allowed = tuple(allowed)
        unknown = sorted(set(y.astype(str)) - set(allowed))
        if unknown:
            raise ValueError(f"unknown {label!r} labels {unknown}; expected a subset of {allowed}")
    classes = pd.unique(y)
    if len(classes) < 2:
        raise ValueError(
            f"label column {label!r} has a single class {str(classes[0])!r} in all {len(df)} "
            "rows; a classifier needs at least two classes to learn from"
        )
    if group is not None:
        if group not in df.columns:
            raise ValueError(f"feature table has no group column {group!r} for grouped CV")
        if df[group].isna().any():
            raise ValueError(f"{int(df[group].isna().sum())} rows have no {group!r} value")
    cols = list(features) if features is not None else feature_columns(df)
    if not cols:
        raise ValueError(
            "feature table has no feature columns (names like 'stop.pitch_R.peak2.mag', "
            f"containing a '.'); columns are {list(df.columns)}"
        )
    absent = [c for c in cols if c not in df.columns]
    if absent:
        raise ValueError(f"feature columns missing from the table: {absent}")
    non_numeric = [c for c in cols if not pd.api.types.is_numeric_dtype(df[c])]
    if non_numeric:
        raise ValueError(f"feature columns must be numeric; these are not: {non_numeric}")
    values = df[cols].to_numpy(dtype=float)
    empty = [c for c, e in zip(cols, np.isnan(values).all(axis=0)) if e]
    if len(empty) == len(cols):
        raise ValueError(
            f"all {len(cols)} feature columns are NaN in every row: no usable feature values"
        )
    if empty:
        if not drop_empty:
            raise ValueError(f"feature columns NaN in every row: {empty}")
        warnings.warn(
            f"leaving out {len(empty)} feature columns that are NaN in every row: {empty}",
            UserWarning,
            stacklevel=2,
        )
        cols = [c for c in cols if c not in set(empty)]
    return cols


def check_feature_frame(X, features: Sequence[str]) -> pd.DataFrame:
    """The columns ``features`` of ``X`` as float64, refusing absent ones clearly.

    Parameters
    ----------
    X : pandas.DataFrame or array-like
        A feature table (extra columns are ignored) or an array whose columns are
        already ``features`` in order.
    features : sequence of str
        Columns the model was trained on.

    Returns
    -------
    pandas.DataFrame
    """
    features = list(features)
    if isinstance(X, pd.DataFrame):
        absent = [c for c in features if c not in X.columns]
        if absent:
            raise ValueError(
                f"input lacks {len(absent)} of the model's {len(features)} feature "
                f"columns: {absent[:10]}{' ...' if len(absent) > 10 else ''}"
            )
        return X.loc[:, features].astype(float)
    arr = np.asarray(X, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != len(features):
        raise ValueError(f"expected an array of shape (n, {len(features)}), got {arr.shape}")
    return pd.DataFrame(arr, columns=features)
