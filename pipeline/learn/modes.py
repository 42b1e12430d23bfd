"""Mode-tracked peak slots: ``peakN`` of a PSD re-slotted by the rigid-body mode it lies at.

The feature table slots each PSD's three largest peaks by frequency (``peak1`` lowest).
So a peak that appears or vanishes renames every peak above it: a rubber screen that
bounces off its mounts in the run-down grows a 1.8 Hz yaw peak, and when a hot (softer)
rubber screen bounces less, that peak is gone and the 4.7 Hz bounce peak moves from
``peak2`` to ``peak1``.  A classifier then compares different modes under one name; on
the simulated hold-out ``stop.F2L_z.peak2.freq`` of the healthy rubber screen lay 12
interquartile ranges from training for exactly this reason.

The thesis compared PSD peaks band by band ("sorted based on their respective frequency
bands", 4.3.1); :mod:`pipeline.features.bands` does that with fixed edges in Hz.  Here
the bands are taken on the physics-normalised frequencies
(:class:`~pipeline.learn.physics.PhysicsNormaliser`: ``log f`` with temperature and mass
taken out), so one band follows one mode however hot or heavy the screen is:

- :meth:`ModeBands.fit` pools, per isolator type and per signal family (the four corners'
  ``z`` signals share their modes, as do ``pitch_L``/``pitch_R`` ...), the normalised
  peak frequencies of the healthy training runs and clusters them with the 1-D gap
  clustering of :func:`pipeline.features.bands.cluster_frequencies` (in log frequency, so
  ``min_gap`` is a relative gap);
- :meth:`ModeBands.transform` puts each run's peaks into the band of the nearest mode
  (edges midway between neighbouring modes) and, where two peaks share a band, keeps the
  one nearest the mode.  A mode a run does not show is NaN, which the trees branch on.

The ``peakN`` frequency and width columns are replaced by ``mode.<phase>.<signal>.m<b>.freq``
and ``.width`` (``b`` counts the type's modes upwards).  Written by hand: the clustering is
the bands module's; no library slots spectral peaks by mode.
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd

from pipeline.features.bands import cluster_frequencies
from pipeline.learn.frames import FrameTransformer
from pipeline.learn.physics import isolator_kind_rows
from pipeline.names import ISOLATOR_KINDS, RBM_SIGNALS

PREFIX = "mode."
_PEAK = re.compile(r"^(?P<key>[a-z]+\.[A-Za-z0-9_]+)\.peak(?P<slot>\d+)\.freq$")
_CORNER_SIGNAL = re.compile(r"^F[12][LR]_(?P<dir>[a-z])$")


def signal_family(key: str) -> str:
    """The signals whose peaks share one set of modes: ``"stop.F2L_z" -> "stop.C_z"``,
    ``"stop.pitch_L" -> "stop.pitch"``; a signal of its own family otherwise."""
    phase, _, sig = key.partition(".")
    m = _CORNER_SIGNAL.match(sig)
    if m:
        return f"{phase}.C_{m.group('dir')}"
    if sig in RBM_SIGNALS:
        return f"{phase}.{sig.rsplit('_', 1)[0]}"
    return key


class ModeBands(FrameTransformer):
    """Normalised feature table -> the same with ``peakN`` slots replaced by mode slots.

    Parameters
    ----------
    max_modes : int, default 4
        Modes kept per isolator type and signal family, the best supported ones.
    min_gap : float, default 0.05
        Gap in normalised ``log f`` (about 5 % in frequency) that separates two modes.
    min_support : float, default 0.1
        A mode must show in at least this fraction of the baseline runs' signals.
    baseline : str or None, default "none"
        Label of the runs whose peaks define the modes (the healthy screens); ``None``, or
        a ``y`` that is not a label vector, uses every training row.

    Attributes
    ----------
    slots_ : dict of str to list of int
        ``"<phase>.<signal>"`` -> the ``peakN`` slots it had in :meth:`fit`.
    modes_ : dict of (str, str) to ndarray
        ``(isolator type, "<phase>.<signal>")`` -> mode centres, normalised ``log f``, ascending.
    feature_names_out_ : list of str
        Columns :meth:`transform` returns: the input's other columns, then the mode
        columns some training row has a value for.
    """

    def __init__(self, max_modes: int = 4, min_gap: float = 0.05, min_support: float = 0.1,
                 baseline: str | None = "none"):
        self.max_modes = max_modes
        self.min_gap = min_gap
        self.min_support = min_support
        self.baseline = baseline

    def _mode_columns(self) -> list[str]:
        return [f"{PREFIX}{key}.m{b + 1}.{q}" for key in self.slots_ for b in range(self.max_modes)
                for q in ("freq", "width")]

    def fit(self, X, y=None):
        """Find each isolator type's modes from the baseline runs' peaks.

        Parameters
        ----------
        X : pandas.DataFrame, shape (n_samples, n_features)
            Output of :class:`~pipeline.learn.physics.PhysicsNormaliser` (``*.freq`` in
            normalised ``log f``) with the ``input.type_*`` columns.
        y : array-like of shape (n_samples,), optional
            Fault labels; rows labelled ``baseline`` define the modes.

        Returns
        -------
        self
        """
        X = self._frame(X)
        if int(self.max_modes) < 1:
            raise ValueError(f"max_modes must be >= 1, got {self.max_modes!r}")
        self.feature_names_in_ = np.asarray([str(c) for c in X.columns], dtype=object)
        self.n_features_in_ = len(self.feature_names_in_)
        slots: dict[str, list[int]] = {}
        for c in self.feature_names_in_:
            m = _PEAK.match(c)
            if m:
                slots.setdefault(m.group("key"), []).append(int(m.group("slot")))
        self.slots_ = {k: sorted(v) for k, v in slots.items()}
        kind = isolator_kind_rows(X)
        rows = np.ones(len(X), dtype=bool)
        labels = None if y is None else np.asarray(y)
        if self.baseline is not None and labels is not None and labels.ndim == 1:
            is_base = labels.astype(str) == str(self.baseline)
            if is_base.any():
                rows = is_base
        families: dict[str, list[str]] = {}
        for key in self.slots_:
            families.setdefault(signal_family(key), []).append(key)
        self.modes_ = {}
        for k in ISOLATOR_KINDS:
            use = rows & (kind == k)
            if not use.any():
                continue
            for members in families.values():
                # One entry per (run, signal); a signal may have fewer slots than its family
                # (a slot no training row filled is dropped upstream).
                per_signal = [row for key in members for row in
                              X.loc[use, [f"{key}.peak{s}.freq" for s in self.slots_[key]]].to_numpy(dtype=float)]
                clusters = cluster_frequencies(per_signal, max_bands=int(self.max_modes),
                                               min_gap=float(self.min_gap), min_support=float(self.min_support))
                centres = np.asarray([np.median(c) for c in clusters], dtype=float)
                for key in members:
                    self.modes_[(k, key)] = centres
        seen = self._slot(X).notna().any(axis=0)
        self._kept = [c for c in self._mode_columns() if seen[c]]
        replaced = set(self._replaced())
        self.feature_names_out_ = [c for c in self.feature_names_in_ if c not in replaced] + self._kept
        return self

    def _replaced(self) -> list[str]:
        return [f"{key}.peak{s}.{q}" for key, sl in self.slots_.items() for s in sl for q in ("freq", "width")]

    def _slot(self, X: pd.DataFrame) -> pd.DataFrame:
        kind = isolator_kind_rows(X)
        cols = self._mode_columns()
        out = np.full((len(X), len(cols)), np.nan)
        j = 0
        for key, sl in self.slots_.items():
            F = X.loc[:, [f"{key}.peak{s}.freq" for s in sl]].to_numpy(dtype=float)
            wcols = [f"{key}.peak{s}.width" for s in sl]
            W = (X.loc[:, wcols].to_numpy(dtype=float) if all(c in X.columns for c in wcols)
                 else np.full_like(F, np.nan))
            for k in ISOLATOR_KINDS:
                centres = self.modes_.get((k, key))
                rows = np.flatnonzero(kind == k)
                if centres is None or centres.size == 0 or rows.size == 0:
                    continue
                edges = np.concatenate(([-np.inf], 0.5 * (centres[1:] + centres[:-1]), [np.inf]))
                f, w = F[rows], W[rows]
                band = np.searchsorted(edges, f, side="right") - 1
                for b, centre in enumerate(centres):
                    dist = np.where((band == b) & np.isfinite(f), np.abs(f - centre), np.inf)
                    pick = dist.argmin(axis=1)
                    ok = np.isfinite(dist.min(axis=1))
                    out[rows[ok], j + 2 * b] = f[ok, pick[ok]]
                    out[rows[ok], j + 2 * b + 1] = w[ok, pick[ok]]
            j += 2 * int(self.max_modes)
        return pd.DataFrame(out, index=X.index, columns=cols)

    def transform(self, X) -> pd.DataFrame:
        """Mode-slotted features, shape (n_samples, len(feature_names_out_))."""
        X = self._fitted_frame(X)
        replaced = set(self._replaced())
        kept = X.loc[:, [c for c in self.feature_names_in_ if c not in replaced]]
        return pd.concat([kept, self._slot(X)[self._kept]], axis=1)


def modes_step(modes) -> list[tuple[str, ModeBands]]:
    """``[("modes", ModeBands(**modes))]``, or ``[]`` when ``modes`` is None/False.

    Parameters
    ----------
    modes : mapping, bool or None
        Keyword arguments of :class:`ModeBands`; ``True`` takes its defaults.
    """
    if modes is None or modes is False:
        return []
    return [("modes", ModeBands() if modes is True else ModeBands(**dict(modes)))]
