"""The fault locator that reads a test beside its commissioning reference.

Its input is a paired table (:mod:`pipeline.reference.pairing`): the test's features and the
same features of its reference as ``ref.<feature>``.  The front end of the trees' locator
(:func:`pipeline.learn.gbt.make_hgb`: physics normaliser, mode slots, corner contrasts),
fitted on the test columns, maps both the test and its reference; the trees get
``[Z_test, Z_test - Z_ref]``.  The difference is where a screen's own healthy scatter
cancels; ``Z_test`` stays in because the hold-out's build-up and heat are not in the
reference, and the normaliser reads them off the test.

Hand-written: scikit-learn has no estimator that maps two column blocks through one fitted
transformer.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from sklearn.base import BaseEstimator, ClassifierMixin, clone
from sklearn.pipeline import Pipeline
from sklearn.utils.validation import check_is_fitted

from pipeline.learn.gbt import make_hgb
from pipeline.learn.svm import group_fit_params
from pipeline.reference.pairing import ref_name, split_columns


def spread_columns(d: np.ndarray) -> np.ndarray:
    """Columns of ``d`` (n, m) with a spread: an all-NaN or constant difference carries nothing
    (and an all-NaN one trips the trees' binning).  Boolean mask, shape (m,)."""
    d = np.asarray(d, dtype=float)
    seen = np.isfinite(d).any(axis=0)
    keep = np.zeros(d.shape[1], dtype=bool)
    keep[seen] = np.nanstd(d[:, seen], axis=0) > 0
    return keep


class ReferenceLocator(ClassifierMixin, BaseEstimator):
    """Classifier on a test's front-end features and their change since commissioning.

    Parameters
    ----------
    front : sklearn transformer
        Maps a frame of test features (named columns) to the model's features; fitted on
        the test columns only (the normaliser's temperature and mass lines are the tests').
    classifier : sklearn classifier
        Fitted on ``[Z_test, Z_test - Z_ref]``; NaN must be allowed (a peak not found).

    Attributes
    ----------
    front_, classifier_ : the fitted clones
    features_ : list of str
        Test feature columns seen in ``fit``.
    referenced_ : list of str
        Those of them whose reference (``ref.`` + name) was there in ``fit``; it must be
        there to predict.  The others' references are NaN.
    test_keep_ : ndarray of bool, shape (n_front_features,)
        The front's features seen at least once in training (an all-NaN one is dropped).
    delta_keep_ : ndarray of bool, shape (n_front_features,)
        The differences with a spread in training (:func:`spread_columns`).
    classes_ : ndarray of str
    """

    def __init__(self, front=None, classifier=None):
        self.front = front
        self.classifier = classifier

    def _blocks(self, X, referenced=None) -> tuple[pd.DataFrame, pd.DataFrame]:
        """Test block and reference block (named as the test columns; NaN where a feature has
        no reference).  ``referenced``: the features whose reference must be there."""
        if not isinstance(X, pd.DataFrame):
            raise TypeError(f"ReferenceLocator reads named test and ref.<feature> columns: pass a pandas DataFrame, "
                            f"not {type(X).__name__}")
        test, have = split_columns(X.columns)
        if referenced is not None:
            wanted = set(referenced)
            lacking = wanted - set(have)
            absent = [c for c in test if c in lacking]
            if absent:
                raise ValueError(f"input lacks the reference of {len(absent)} features seen in fit: "
                                 f"{[ref_name(c) for c in absent[:5]]}")
            have = [c for c in have if c in wanted]
        R = pd.DataFrame(np.nan, index=X.index, columns=test)
        R[have] = X[[ref_name(c) for c in have]].to_numpy(dtype=float)
        return X[test].astype(float), R

    def _fitted_blocks(self, X) -> tuple[pd.DataFrame, pd.DataFrame]:
        """:meth:`_blocks` of ``X`` in the columns seen in ``fit``; refuses a test feature it lacks."""
        T, R = self._blocks(X, self.referenced_)
        absent = [c for c in self.features_ if c not in T.columns]
        if absent:
            raise ValueError(f"input lacks {len(absent)} test features seen in fit: {absent[:5]}")
        return T[self.features_], R[self.features_]

    def _fit_front(self, X, y, mass_change=None) -> tuple[pd.DataFrame, pd.DataFrame]:
        """Fit the front on the test columns of ``X``; record the columns seen; return the blocks."""
        if self.front is None or self.classifier is None:
            raise ValueError("ReferenceLocator needs a front and a classifier (make_hgb_ref builds both)")
        T, R = self._blocks(X)
        self.features_ = list(T.columns)
        self.referenced_ = split_columns(X.columns)[1]
        self.front_ = clone(self.front).fit(T, y, **group_fit_params(self.front, None, mass_change))
        return T, R

    def _design(self, X) -> np.ndarray:
        T, R = self._fitted_blocks(X)
        zt = np.asarray(self.front_.transform(T), dtype=float)
        zr = np.asarray(self.front_.transform(R), dtype=float)
        return np.hstack([zt[:, self.test_keep_], (zt - zr)[:, self.delta_keep_]])

    def fit(self, X, y, mass_change=None):
        """Fit on a paired table ``X`` (n, 2 f) and labels ``y`` (n,).

        ``mass_change`` (n,), the simulated relative mass change, goes to the front-end
        steps whose ``fit`` takes it (the physics normaliser's mass line).
        """
        T, R = self._fit_front(X, y, mass_change)
        zt = np.asarray(self.front_.transform(T), dtype=float)
        d = zt - np.asarray(self.front_.transform(R), dtype=float)
        self.test_keep_ = np.isfinite(zt).any(axis=0)
        self.delta_keep_ = spread_columns(d)
        self.classifier_ = clone(self.classifier).fit(np.hstack([zt[:, self.test_keep_], d[:, self.delta_keep_]]), y)
        self.classes_ = self.classifier_.classes_
        return self

    def predict_proba(self, X) -> np.ndarray:
        """Class probabilities, shape (n, n_classes), columns ``classes_``."""
        check_is_fitted(self, "classifier_")
        return self.classifier_.predict_proba(self._design(X))

    def predict(self, X) -> np.ndarray:
        check_is_fitted(self, "classifier_")
        return self.classifier_.predict(self._design(X))

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        return tags


def make_hgb_ref(ranking=None, **hgb) -> ReferenceLocator:
    """The trees' locator (:func:`~pipeline.learn.gbt.make_hgb`, same keyword arguments) on a
    test and its commissioning reference: its steps before ``clf`` are the front, ``clf`` the
    classifier."""
    pipe = make_hgb(ranking=ranking, **hgb)
    return ReferenceLocator(front=Pipeline(pipe.steps[:-1]), classifier=pipe.steps[-1][1])
