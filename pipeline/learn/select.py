"""Feature selection by the sensitivity ranking (or, lacking one, a univariate F-test)."""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.feature_selection import f_classif
from sklearn.utils.validation import check_is_fitted, validate_data

from pipeline.learn.features import ranking_order, select_by_ranking


class RankedFeatureSelector(TransformerMixin, BaseEstimator):
    """Keep the ``k_features`` best features of a sensitivity ranking.

    Works on a DataFrame by column name, so it sits first in a pipeline, before
    imputation, and tolerates NaN.  Without a ranking it falls back to the
    ``SelectKBest(f_classif)`` idea, scoring on a median-imputed copy.

    Parameters
    ----------
    ranking : pandas.DataFrame, sequence of str or None, default None
        Sensitivity ranking (``feature``/``score``/``rank`` table or names best first).
    k_features : int or None, default None
        How many features to keep; ``None`` keeps all ranked features (or, without a
        ranking, every column).
    always : str or tuple of str, default ("input.", "phys.", "mode.", "contrast.")
        Columns whose name starts with one of these are kept on top of the
        ``k_features``: known test conditions (:mod:`pipeline.learn.inputs`), the
        physics normaliser's estimates (:mod:`pipeline.learn.physics`), the mode slots
        (:mod:`pipeline.learn.modes`) and the corner contrasts
        (:mod:`pipeline.learn.contrasts`), not ranked vibration features.
    exclude : str or tuple of str, default ()
        Columns whose name starts with one of these are never kept, whatever the
        ranking or ``always`` say (e.g. ``"coast.ods."``: features one model cannot use
        and the others can, in one shared feature table).

    Attributes
    ----------
    feature_names_in_ : ndarray of str
        Columns seen in :meth:`fit` (DataFrame input only; arrays are named x0, x1 ...).
    selected_ : list of str
        Kept features, best first.
    support_ : ndarray of int
        Positions of ``selected_`` in ``feature_names_in_``.
    """

    def __init__(self, ranking=None, k_features: int | None = None,
                 always: str | tuple = ("input.", "phys.", "mode.", "contrast."), exclude: str | tuple = ()):
        self.ranking = ranking
        self.k_features = k_features
        self.always = always
        self.exclude = exclude

    def fit(self, X, y=None):
        """Choose the features.

        Parameters
        ----------
        X : pandas.DataFrame or array-like of shape (n_samples, n_features)
        y : array-like of shape (n_samples,), optional
            Needed only for the F-test fallback with ``k_features`` set.

        Returns
        -------
        self
        """
        arr = validate_data(self, X, ensure_all_finite="allow-nan", dtype="numeric")
        names = self._names(X)
        pos = {n: i for i, n in enumerate(names)}
        if self.exclude:
            dropped = _prefixes(self.exclude)
            names = [n for n in names if not n.startswith(dropped)]
            if not names:
                raise ValueError(f"exclude={self.exclude!r} leaves none of the {len(pos)} feature columns")
            arr = np.asarray(arr)[:, [pos[n] for n in names]]
        k = self.k_features
        if k is not None:
            k = int(k)
            if k < 1:
                raise ValueError(f"k_features must be >= 1 or None, got {self.k_features!r}")
        if self.ranking is not None and len(ranking_order(self.ranking)) > 0:
            selected = select_by_ranking(names, self.ranking, k)
        elif k is None or k >= len(names):
            selected = list(names)
        else:
            if y is None:
                raise ValueError("the F-test fallback (no ranking) needs y in fit")
            arr = np.asarray(arr, dtype=float)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                warnings.simplefilter("ignore", UserWarning)
                med = np.nan_to_num(np.nanmedian(arr, axis=0), nan=0.0)
                filled = np.where(np.isnan(arr), med, arr)
                scores, _ = f_classif(filled, np.asarray(y))
            scores = np.nan_to_num(scores, nan=-np.inf)
            order = np.argsort(-scores, kind="stable")[:k]
            selected = [names[i] for i in order]
        if self.always:
            prefixes = _prefixes(self.always)
            selected = [n for n in selected if not n.startswith(prefixes)]
            selected += [n for n in names if n.startswith(prefixes)]
        self.selected_ = list(selected)
        self.support_ = np.asarray([pos[n] for n in self.selected_], dtype=int)
        return self

    def transform(self, X):
        """The selected columns, as a float ndarray (NaN kept for the imputer)."""
        check_is_fitted(self, "selected_")
        if isinstance(X, pd.DataFrame) and hasattr(self, "feature_names_in_"):
            absent = [c for c in self.selected_ if c not in X.columns]
            if absent:
                raise ValueError(f"input lacks selected feature columns: {absent[:10]}")
            # by name: extra or re-ordered columns are fine
            return X.loc[:, self.selected_].to_numpy(dtype=float)
        arr = validate_data(self, X, reset=False, ensure_all_finite="allow-nan", dtype="numeric")
        return np.asarray(arr, dtype=float)[:, self.support_]

    def get_feature_names_out(self, input_features=None):
        """Names of the kept features."""
        check_is_fitted(self, "selected_")
        return np.asarray(self.selected_, dtype=object)

    def _names(self, X) -> list[str]:
        if hasattr(self, "feature_names_in_"):
            return [str(c) for c in self.feature_names_in_]
        return [f"x{i}" for i in range(self.n_features_in_)]

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        return tags


def _prefixes(spec: str | tuple) -> tuple[str, ...]:
    return (spec,) if isinstance(spec, str) else tuple(str(p) for p in spec)
