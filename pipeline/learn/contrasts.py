"""Corner contrasts: the four corners' values of a feature, re-expressed as differences.

A build-up of mass, hot elastomers or a slower coast-down move all four corners of a
feature together; a faulty isolator moves its own corner (and its neighbours less).  So
for every feature measured at the four brackets ``a = F1R, b = F1L, c = F2R, d = F2L``
(after :class:`~pipeline.learn.physics.PhysicsNormaliser`, mostly logarithms, so that a
difference is a ratio) the corner-contrast columns are::

    lr1 = a - b              left/right at the feed end (F1)
    lr2 = c - d              left/right at the discharge end (F2)
    fb  = (a + b) - (c + d)  feed end against discharge end
    tw  = (a - b) - (c - d)  twist: the two ends' left/right differences against each other

A uniform change cancels in each of them exactly, whatever its size: a classifier reading
these does not have to extrapolate when the nuisances go beyond the training ranges.  The
original columns stay beside them, since ``none`` against ``all`` is a matter of absolute
level.  Trees especially need this spelt out: a split is on one column, and a difference of
two columns costs a forest many splits to approximate.

Written by hand: the transform is four sums per feature; scikit-learn has no corner notion.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from pipeline.learn.frames import FrameTransformer
from pipeline.names import CORNERS

PREFIX = "contrast."
#: Contrast name -> corner weights (F1R, F1L, F2R, F2L).
CONTRASTS = {
    "lr1": (1.0, -1.0, 0.0, 0.0),
    "lr2": (0.0, 0.0, 1.0, -1.0),
    "fb": (1.0, 1.0, -1.0, -1.0),
    "tw": (1.0, -1.0, -1.0, 1.0),
}
_FIRST = CORNERS[0]


def corner_quartets(names) -> list[tuple[str, tuple[str, str, str, str]]]:
    """Features present at all four corners: ``(template, (F1R, F1L, F2R, F2L) names)``.

    The template is the name with the corner written ``C`` (``stop.C_z.peak1.freq``).

    Parameters
    ----------
    names : iterable of str
        Column names.

    Returns
    -------
    list of (str, tuple of str)
        In the order the ``F1R`` columns appear.
    """
    present = set(names)
    out = []
    for n in names:
        if _FIRST not in n:
            continue
        quartet = tuple(n.replace(_FIRST, c) for c in CORNERS)
        if all(q in present for q in quartet):
            out.append((n.replace(_FIRST, "C"), quartet))
    return out


class CornerContrasts(FrameTransformer):
    """Append ``contrast.<kind>.<template>`` columns for every four-corner feature.

    Parameters
    ----------
    kinds : sequence of str, default ("lr1", "lr2", "fb", "tw")
        Which contrasts (:data:`CONTRASTS`).
    keep_original : bool, default True
        Pass the input columns on as well.

    Attributes
    ----------
    feature_names_in_ : ndarray of str
        Columns seen in :meth:`fit`.
    quartets_ : list of (str, tuple of str)
        The four-corner features found (:func:`corner_quartets`).
    contrasts_ : list of str
        Contrast columns returned: those some training row has all four corners for.
    feature_names_out_ : list of str
        Columns :meth:`transform` returns.
    """

    def __init__(self, kinds=tuple(CONTRASTS), keep_original: bool = True):
        self.kinds = kinds
        self.keep_original = keep_original

    def fit(self, X, y=None):
        """Find the four-corner features of ``X`` (pandas.DataFrame, shape (n, n_features))."""
        X = self._frame(X)
        unknown = [k for k in self.kinds if k not in CONTRASTS]
        if unknown:
            raise ValueError(f"unknown corner contrast(s) {unknown}; choose from {list(CONTRASTS)}")
        self.feature_names_in_ = np.asarray([str(c) for c in X.columns], dtype=object)
        self.n_features_in_ = len(self.feature_names_in_)
        self.quartets_ = corner_quartets(list(self.feature_names_in_))
        # A contrast no training row has all four corners for carries nothing (and trips tree binning).
        seen = self._contrasts(X).notna().any(axis=0)
        self.contrasts_ = [n for n in seen.index if seen[n]]
        self.feature_names_out_ = [*(self.feature_names_in_ if self.keep_original else []), *self.contrasts_]
        return self

    def _contrasts(self, X: pd.DataFrame) -> pd.DataFrame:
        if not self.quartets_:
            return pd.DataFrame(index=X.index)
        W = np.array([CONTRASTS[k] for k in self.kinds], dtype=float).T   # (4, n_kinds)
        V = np.stack([X.loc[:, list(q)].to_numpy(dtype=float) for _, q in self.quartets_])  # (n_q, n, 4)
        C = np.einsum("qnc,ck->nqk", V, W).reshape(len(X), -1)
        names = [f"{PREFIX}{k}.{t}" for t, _ in self.quartets_ for k in self.kinds]
        return pd.DataFrame(C, index=X.index, columns=names)

    def transform(self, X) -> pd.DataFrame:
        """The input columns (if kept) and the contrasts, shape (n_samples, n_out)."""
        X = self._fitted_frame(X)
        blocks = [X.loc[:, list(self.feature_names_in_)]] if self.keep_original else []
        blocks.append(self._contrasts(X).loc[:, self.contrasts_])
        return pd.concat(blocks, axis=1)


def contrast_step(contrasts) -> list[tuple[str, CornerContrasts]]:
    """``[("contrasts", CornerContrasts(...))]``, or ``[]`` when ``contrasts`` is falsy.

    Parameters
    ----------
    contrasts : bool, sequence of str or None
        ``True`` for all :data:`CONTRASTS`, a sequence for some of them.
    """
    if not contrasts:
        return []
    if contrasts is True:
        return [("contrasts", CornerContrasts())]
    return [("contrasts", CornerContrasts(kinds=tuple(contrasts)))]
