"""Frequency bands that keep ``peakN`` on the same mode across runs.

Peaks of two PSDs are only compared when they lie in similar frequency ranges (thesis
4.3.1-4.3.2: "the PSD features were sorted based on their respective frequency bands").
A band set is fitted once on a baseline set and then applied to every run: slot ``k``
takes the largest peak inside band ``k``.  So when a fault shifts a mode, or makes it
outgrow another, ``peak2`` still means the same mode, and a mode that vanishes leaves its
slot NaN instead of shifting the others down.

Two ways to get the bands:

- :func:`fit_bands`: cluster the peak frequencies of the baseline PSDs (1-D gap
  clustering; clusters seen in too few baseline runs are dropped as spurious);
- :func:`bands_from_frequencies`: from known modal frequencies (e.g. the baseline EMA or
  the screen model).

Either way the edges lie midway between neighbouring clusters or modes.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping

import numpy as np


def bands_from_frequencies(freqs: Iterable[float], lo: float = 1.5, hi: float = 20.0) -> np.ndarray:
    """Band edges around known mode frequencies, Hz: ``[lo, midpoints..., hi]``.

    Frequencies outside ``[lo, hi]`` are ignored.
    """
    f = np.sort(np.asarray([v for v in freqs if lo <= v <= hi], dtype=float))
    mids = 0.5 * (f[1:] + f[:-1])
    return np.concatenate(([lo], mids, [hi]))


def cluster_frequencies(
    freqs_per_run: Iterable[np.ndarray],
    *,
    max_bands: int = 3,
    min_gap: float = 0.75,
    min_support: float = 0.3,
) -> list[np.ndarray]:
    """Cluster peak frequencies pooled over baseline runs.

    Parameters
    ----------
    freqs_per_run : iterable of ndarray
        Peak frequencies (Hz) of each baseline PSD; NaNs are ignored.
    max_bands : int
        At most this many clusters are kept, the best supported ones.
    min_gap : float
        Hz; sorted frequencies further apart than this start a new cluster.
    min_support : float
        A cluster must hold a peak from at least this fraction of the runs.

    Returns
    -------
    list of ndarray
        Member frequencies of each kept cluster, ascending by frequency.
    """
    runs = [np.asarray(r, dtype=float) for r in freqs_per_run]
    n_runs = len(runs)
    f = np.concatenate([r[np.isfinite(r)] for r in runs]) if runs else np.empty(0)
    rid = np.concatenate([np.full(np.isfinite(r).sum(), i) for i, r in enumerate(runs)]) if runs else np.empty(0)
    if f.size == 0:
        return []
    order = np.argsort(f)
    f, rid = f[order], rid[order]
    splits = np.flatnonzero(np.diff(f) > min_gap) + 1
    groups = [(g, r) for g, r in zip(np.split(f, splits), np.split(rid, splits))]
    support = np.array([np.unique(r).size / n_runs for _, r in groups])
    ok = np.flatnonzero(support >= min_support)
    best = ok[np.argsort(-support[ok], kind="stable")][:max_bands]
    return [groups[i][0] for i in sorted(best)]


def edges_from_clusters(clusters: list[np.ndarray], lo: float, hi: float) -> np.ndarray:
    """Edges midway between the nearest members of neighbouring clusters, Hz."""
    mids = [0.5 * (a.max() + b.min()) for a, b in zip(clusters[:-1], clusters[1:])]
    return np.asarray([lo, *mids, hi], dtype=float)


@dataclass
class PeakBands:
    """Band edges per PSD, keyed ``"<phase>.<signal>"`` (e.g. ``"stop.pitch_R"``).

    A key not present falls back to ``default`` (edges for every PSD), then to no bands.
    """

    edges: dict[str, np.ndarray] = field(default_factory=dict)
    default: np.ndarray | None = None

    def get(self, key: str) -> np.ndarray | None:
        e = self.edges.get(key)
        return e if e is not None else self.default

    def to_dict(self) -> dict:
        return {
            "edges": {k: [float(v) for v in e] for k, e in self.edges.items()},
            "default": None if self.default is None else [float(v) for v in self.default],
        }

    @classmethod
    def from_dict(cls, d: Mapping) -> "PeakBands":
        default = d.get("default")
        return cls(
            edges={k: np.asarray(v, dtype=float) for k, v in d.get("edges", {}).items()},
            default=None if default is None else np.asarray(default, dtype=float),
        )

    def save(self, path: str | os.PathLike) -> Path:
        from pipeline.io.atomic import write_text

        return write_text(path, json.dumps(self.to_dict(), indent=1))

    @classmethod
    def load(cls, path: str | os.PathLike) -> "PeakBands":
        return cls.from_dict(json.loads(Path(path).read_text()))


def fit_bands(
    peak_freqs: Mapping[str, Iterable[np.ndarray]],
    *,
    n_bands: int = 3,
    lo: float = 1.5,
    hi: float = 20.0,
    min_gap: float = 0.75,
    min_support: float = 0.3,
) -> PeakBands:
    """Fit bands per PSD key from baseline peak frequencies.

    Parameters
    ----------
    peak_freqs : mapping key -> iterable of ndarray
        For each ``"<phase>.<signal>"``, the peak frequencies (Hz) of the baseline runs,
        one array per run (e.g. the ``n_peaks`` largest candidates).
    n_bands, lo, hi, min_gap, min_support
        See :func:`cluster_frequencies`; ``lo``/``hi`` are the outer edges, Hz.

    Returns
    -------
    PeakBands
        Keys without any supported cluster are left out (no bands there).
    """
    out = PeakBands()
    for key, runs in peak_freqs.items():
        cl = cluster_frequencies(list(runs), max_bands=n_bands, min_gap=min_gap, min_support=min_support)
        if cl:
            out.edges[key] = edges_from_clusters(cl, lo, hi)
    return out
