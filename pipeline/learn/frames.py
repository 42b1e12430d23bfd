"""The base of the learn steps that work on named feature columns (a DataFrame in, a DataFrame out).

The physics normaliser, the mode slots and the corner contrasts find their inputs by name
(``stop.F2L_z.peak2.freq``), so they refuse arrays, refuse a frame that lacks a column they
were fitted on, pass NaN through, and report the columns they return.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils.validation import check_is_fitted


class FrameTransformer(TransformerMixin, BaseEstimator):
    """Mixin of a named-column step; a subclass sets ``feature_names_in_`` and
    ``feature_names_out_`` in ``fit``."""

    def _frame(self, X) -> pd.DataFrame:
        if not isinstance(X, pd.DataFrame):
            raise TypeError(f"{type(self).__name__} works on named feature columns: pass a pandas DataFrame, "
                            f"not {type(X).__name__}")
        return X

    def _fitted_frame(self, X) -> pd.DataFrame:
        """``X`` checked against the columns seen in ``fit``."""
        check_is_fitted(self, "feature_names_out_")
        X = self._frame(X)
        absent = [c for c in self.feature_names_in_ if c not in X.columns]
        if absent:
            raise ValueError(f"input lacks {len(absent)} columns seen in fit: {absent[:10]}")
        return X

    def get_feature_names_out(self, input_features=None):
        """Names of the columns ``transform`` returns."""
        check_is_fitted(self, "feature_names_out_")
        return np.asarray(self.feature_names_out_, dtype=object)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        return tags
