"""Baselines every classifier must beat: majority class and the static-deflection rule.

The static-deflection rule is the idea behind the twice-suspended-mass method (TSMM,
thesis Section 1.2.1.2, Peng et al.): an isolator that has gone soft compresses more
under the same static load.  Compare each corner's static compression with a
reference (the healthy mean, or the expected load-share compression) and flag the
corners that deviate by more than a threshold.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.dummy import DummyClassifier
from sklearn.utils.validation import check_is_fitted

from pipeline.names import CORNERS, FAULT_CLASSES

STATIC_PREFIX = "static_compression_"
STATIC_COLUMNS: tuple[str, ...] = tuple(f"{STATIC_PREFIX}{c}" for c in CORNERS)


def make_majority(random_state: int | None = 0) -> DummyClassifier:
    """Majority-class baseline (predicts the most frequent training label).

    Returns
    -------
    sklearn.dummy.DummyClassifier
        ``strategy="prior"``: predicts the majority class, probabilities = class priors.
    """
    return DummyClassifier(strategy="prior", random_state=random_state)


def has_static_compression(df: pd.DataFrame) -> pd.Series:
    """Rows whose four static compressions are all known (boolean Series)."""
    if not all(c in df.columns for c in STATIC_COLUMNS):
        return pd.Series(False, index=df.index)
    return df.loc[:, list(STATIC_COLUMNS)].notna().all(axis=1)


class StaticDeflectionRule(ClassifierMixin, BaseEstimator):
    """Locate a faulty corner from static compressions (TSMM idea).

    For each corner the relative deviation ``d = (s - s_ref) / s_ref`` of its static
    compression ``s`` from the reference ``s_ref`` is computed.  Corners with
    ``|d| > threshold`` are flagged: none flagged -> ``"none"``; at least ``min_all``
    flagged -> ``"all"``; otherwise the flagged corner with the largest ``|d|``.

    Parameters
    ----------
    threshold : float, default 0.10
        Relative deviation that flags a corner.
    reference : {"healthy_mean", "median", "expected"}, default "healthy_mean"
        ``"healthy_mean"``: per-corner mean over training rows labelled ``"none"``
        (all rows when ``y`` is not given or has no ``"none"``); ``"median"``: the
        per-corner median over all training rows; ``"expected"``: the compressions
        given in ``expected`` (e.g. load share / stiffness from the screen model).
    expected : mapping of str to float, optional
        Expected compression (m) per corner name, for ``reference="expected"``.
    min_all : int, default 3
        Flagged corners from which the verdict is ``"all"``.
    on_missing : {"raise", "none"}, default "raise"
        Rows with an unknown compression: refuse, or predict ``"none"``.

    Attributes
    ----------
    reference_ : ndarray of shape (4,)
        Reference compressions, ``CORNERS`` order.
    classes_ : ndarray of str
        ``FAULT_CLASSES``.
    """

    def __init__(
        self,
        threshold: float = 0.10,
        reference: str = "healthy_mean",
        expected: Mapping[str, float] | None = None,
        min_all: int = 3,
        on_missing: str = "raise",
    ):
        self.threshold = threshold
        self.reference = reference
        self.expected = expected
        self.min_all = min_all
        self.on_missing = on_missing

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        return tags

    def _compressions(self, X) -> np.ndarray:
        if not isinstance(X, pd.DataFrame):
            arr = np.asarray(X, dtype=float)
            if arr.ndim != 2 or arr.shape[1] != 4:
                raise ValueError("static-deflection rule needs a table with static_compression_* columns")
            return arr
        absent = [c for c in STATIC_COLUMNS if c not in X.columns]
        if absent:
            raise ValueError(
                f"static-deflection rule needs the columns {list(STATIC_COLUMNS)}; missing {absent}"
            )
        return X.loc[:, list(STATIC_COLUMNS)].to_numpy(dtype=float)

    def fit(self, X, y=None):
        """Fix the reference compressions.

        Parameters
        ----------
        X : pandas.DataFrame
            With ``static_compression_F1R..F2L`` (m).
        y : array-like of str, optional
            ``fault_corner`` labels (for ``reference="healthy_mean"``).

        Returns
        -------
        self
        """
        if self.on_missing not in ("raise", "none"):
            raise ValueError(f"on_missing must be 'raise' or 'none', got {self.on_missing!r}")
        self.classes_ = np.asarray(FAULT_CLASSES, dtype=object)
        if self.reference == "expected":
            if not self.expected:
                raise ValueError("reference='expected' needs expected={corner: compression}")
            missing = [c for c in CORNERS if c not in self.expected]
            if missing:
                raise ValueError(f"expected compressions missing for corners {missing}")
            ref = np.asarray([float(self.expected[c]) for c in CORNERS])
        else:
            S = self._compressions(X)
            known = ~np.isnan(S).any(axis=1)
            if self.reference == "healthy_mean":
                if y is not None and np.any(np.asarray(y)[known] == "none"):
                    rows = known & (np.asarray(y) == "none")
                else:
                    rows = known
                if not rows.any():
                    raise ValueError("no training row has all four static compressions")
                ref = S[rows].mean(axis=0)
            elif self.reference == "median":
                if not known.any():
                    raise ValueError("no training row has all four static compressions")
                ref = np.median(S[known], axis=0)
            else:
                raise ValueError(
                    f"reference must be 'healthy_mean', 'median' or 'expected', got {self.reference!r}"
                )
        if np.any(ref <= 0) or np.isnan(ref).any():
            raise ValueError(f"reference compressions must be positive, got {ref}")
        self.reference_ = ref
        self.n_features_in_ = 4
        return self

    def deviation(self, X) -> pd.DataFrame:
        """Relative deviation of each corner's compression from the reference."""
        check_is_fitted(self, "reference_")
        S = self._compressions(X)
        index = X.index if isinstance(X, pd.DataFrame) else None
        return pd.DataFrame((S - self.reference_) / self.reference_,
                            columns=[f"dev_{c}" for c in CORNERS], index=index)

    def predict(self, X) -> np.ndarray:
        """``fault_corner`` per row."""
        d = self.deviation(X).to_numpy()
        unknown = np.isnan(d).any(axis=1)
        if unknown.any() and self.on_missing == "raise":
            raise ValueError(
                f"{int(unknown.sum())} rows have unknown static compressions; filter with "
                "has_static_compression() or set on_missing='none'"
            )
        a = np.nan_to_num(np.abs(d), nan=0.0)
        flagged = a > self.threshold
        out = np.asarray(CORNERS, dtype=object)[np.argmax(a, axis=1)]
        out[~flagged.any(axis=1)] = "none"
        out[flagged.sum(axis=1) >= int(self.min_all)] = "all"
        out[unknown] = "none"
        return out

    def predict_proba(self, X) -> np.ndarray:
        """One-hot probabilities over ``FAULT_CLASSES`` (a rule has no confidence)."""
        pred = self.predict(X)
        proba = np.zeros((len(pred), len(self.classes_)))
        idx = {c: i for i, c in enumerate(self.classes_)}
        proba[np.arange(len(pred)), [idx[p] for p in pred]] = 1.0
        return proba
