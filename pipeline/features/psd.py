"""Welch displacement PSDs and their peaks (thesis 3.9.2 and 3.9.4 steps 3-5).

The PSD itself is :func:`scipy.signal.welch`; peaks are :func:`scipy.signal.find_peaks`,
:func:`scipy.signal.peak_prominences` and :func:`scipy.signal.peak_widths`.  This module
only chooses their arguments and converts units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal

#: m -> mm for amplitudes, m² -> mm² for PSD values.
MM = 1e3
MM2 = 1e6


def decimated_welch_args(x: np.ndarray, fs: float, nperseg: int, noverlap: int | None, nfft: int,
                         decimate: int = 1, *, axis: int = 0) -> tuple[np.ndarray, float, int, int, int]:
    """``x`` decimated by ``decimate`` and the Welch arguments scaled alike.

    Keeps the block duration, overlap and frequency grid of the full-rate recipe
    (:func:`scipy.signal.resample_poly`, Kaiser anti-alias filter).  ``noverlap``
    defaults to 75 % of ``nperseg``; ``decimate`` must divide ``nperseg``, ``noverlap``
    and ``nfft``.

    Returns
    -------
    x, fs, nperseg, noverlap, nfft
        The decimated signals and the arguments for :func:`scipy.signal.welch` / ``csd``.
    """
    if noverlap is None:
        noverlap = int(0.75 * nperseg)
    if decimate > 1:
        q = int(decimate)
        if nperseg % q or noverlap % q or nfft % q:
            raise ValueError(f"decimate={q} must divide nperseg={nperseg}, noverlap={noverlap} and nfft={nfft}")
        # 'line' padding avoids an edge step, whose leakage the 1/ω⁴ scaling would amplify.
        x = signal.resample_poly(x, 1, q, axis=axis, padtype="line")
        fs, nperseg, noverlap, nfft = fs / q, nperseg // q, noverlap // q, nfft // q
    return x, fs, nperseg, noverlap, nfft


def welch_displacement_psd(
    x: np.ndarray,
    fs: float,
    *,
    nperseg: int = 2048,
    noverlap: int | None = None,
    nfft: int = 8192,
    window: str = "hann",
    axis: int = 0,
    units: str = "mm",
    decimate: int = 1,
) -> tuple[np.ndarray, np.ndarray]:
    """Displacement PSD of acceleration signals, integrated twice in the frequency domain.

    The acceleration PSD from :func:`scipy.signal.welch` (density scaling) is divided by
    ``(2πf)⁴``, i.e. by ``|(iω)²|²`` (thesis 3.9.4 step 4).  The DC bin is set to 0.

    Parameters
    ----------
    x : ndarray, shape (n,) or (n, n_signals) for ``axis=0``
        Acceleration in m/s².
    fs : float
        Sampling rate, Hz.
    nperseg, noverlap, nfft, window
        Passed to :func:`scipy.signal.welch`; ``noverlap`` defaults to 75 % of ``nperseg``.
    axis : int
        Time axis of ``x``.
    units : {"mm", "m"}
        ``"mm"`` gives mm²/Hz, ``"m"`` gives m²/Hz.
    decimate : int
        Decimate by this factor first (:func:`scipy.signal.resample_poly`, Kaiser
        anti-alias filter) and divide ``nperseg``, ``noverlap`` and ``nfft`` by it, which
        keeps the block duration, overlap and frequency grid of the full-rate recipe.
        Only the band below ``fs / (2 decimate)`` survives; below about 0.8 of that
        Nyquist frequency the PSD matches the full-rate one to a few 0.1 %.  It must
        divide ``nperseg``, ``noverlap`` and ``nfft``.

    Returns
    -------
    f : ndarray, shape (nfft // 2 + 1,)
        Frequencies, Hz.
    P : ndarray
        Displacement PSD, shaped like ``x`` with the time axis replaced by frequency.
    """
    x, fs, nperseg, noverlap, nfft = decimated_welch_args(x, fs, nperseg, noverlap, nfft, decimate, axis=axis)
    f, paa = signal.welch(
        x, fs, window=window, nperseg=nperseg, noverlap=noverlap, nfft=nfft, scaling="density", axis=axis
    )
    w4 = (2.0 * np.pi * f) ** 4
    scale = np.zeros_like(f)
    scale[1:] = (MM2 if units == "mm" else 1.0) / w4[1:]
    shape = [1] * paa.ndim
    shape[axis] = f.size
    return f, paa * scale.reshape(shape)


def band_rms(f: np.ndarray, P: np.ndarray, band: tuple[float, float], *, axis: int = 0) -> np.ndarray:
    """RMS within ``band`` (Hz): the square root of the PSD integrated over it.

    Parameters
    ----------
    f : ndarray, shape (nf,)
        Uniform frequency grid, Hz.
    P : ndarray
        PSD along ``axis`` (U²/Hz).

    Returns
    -------
    ndarray
        RMS in U, ``P``'s shape without ``axis``.
    """
    sel = (f >= band[0]) & (f <= band[1])
    Pb = np.compress(sel, P, axis=axis)
    return np.sqrt(np.trapezoid(Pb, f[sel], axis=axis))


@dataclass(frozen=True)
class Peaks:
    """Peaks of one PSD, all arrays of the same length (one entry per slot or candidate).

    Attributes
    ----------
    freq : Hz.  mag : PSD units (mm²/Hz).  width : Hz, at ``mag * width_ratio``.
    rms : sqrt of the PSD integrated over the width (mm).  left, right : Hz, the width's
    ends.  prominence : PSD units (:func:`scipy.signal.peak_prominences`).
    """

    freq: np.ndarray
    mag: np.ndarray
    width: np.ndarray
    rms: np.ndarray
    left: np.ndarray
    right: np.ndarray
    prominence: np.ndarray

    FIELDS = ("freq", "mag", "width", "rms", "left", "right", "prominence")

    def __len__(self) -> int:
        return int(self.freq.size)

    def take(self, idx: np.ndarray) -> "Peaks":
        """Subset by integer index; an index of -1 gives a NaN slot."""
        idx = np.asarray(idx, dtype=int)
        out = {}
        for name in self.FIELDS:
            v = getattr(self, name)
            padded = np.append(v, np.nan)
            out[name] = padded[np.where(idx < 0, v.size, idx)]
        return Peaks(**out)

    @classmethod
    def empty(cls, n: int = 0) -> "Peaks":
        nan = np.full(n, np.nan)
        return cls(*(nan.copy() for _ in cls.FIELDS))


def find_psd_peaks(
    f: np.ndarray,
    P: np.ndarray,
    *,
    search_band: tuple[float, float] = (1.5, 20.0),
    width_ratio: float = 1.0 / np.sqrt(2.0),
    min_rel_prominence: float = 0.01,
    n_candidates: int = 8,
) -> Peaks:
    """All peak candidates of a PSD in ``search_band``, largest first.

    The width is taken where the PSD falls to ``peak * width_ratio`` (the thesis's
    "half-power point", peak/√2), searched no further than the peak's prominence bases so
    that a shoulder on a larger peak's flank is bounded by the valley between them.

    Parameters
    ----------
    f : ndarray, shape (nf,)
        Uniform frequency grid, Hz.
    P : ndarray, shape (nf,)
        PSD (mm²/Hz).
    search_band : (float, float)
        Hz; peaks outside are ignored (the integrated PSD blows up towards 0 Hz).
    width_ratio : float
        Height of the width line relative to the peak.
    min_rel_prominence : float
        Peaks less prominent than this fraction of the band maximum are ripple.
    n_candidates : int
        At most this many, by height.

    Returns
    -------
    Peaks
        Sorted by magnitude, descending.
    """
    P = np.asarray(P, dtype=float)
    if not np.all(np.isfinite(P)):
        return Peaks.empty()
    idx, _ = signal.find_peaks(P)
    idx = idx[(f[idx] >= search_band[0]) & (f[idx] <= search_band[1])]
    if idx.size == 0:
        return Peaks.empty()
    prom, lb, rb = signal.peak_prominences(P, idx)
    ref = P[(f >= search_band[0]) & (f <= search_band[1])].max()
    keep = prom >= min_rel_prominence * ref
    idx, prom, lb, rb = idx[keep], prom[keep], lb[keep], rb[keep]
    order = np.argsort(P[idx])[::-1][:n_candidates]
    idx, prom, lb, rb = idx[order], prom[order], lb[order], rb[order]
    heights = P[idx]
    # Passing the peak heights as "prominences" puts the width line at
    # height - height * (1 - ratio) = height * ratio, an absolute level as in the thesis.
    w, _, lips, rips = signal.peak_widths(P, idx, rel_height=1.0 - width_ratio, prominence_data=(heights, lb, rb))
    df = f[1] - f[0]
    left, right = f[0] + lips * df, f[0] + rips * df
    cum = np.concatenate(([0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * df)))
    grid = np.arange(P.size, dtype=float)
    ms = np.interp(rips, grid, cum) - np.interp(lips, grid, cum)
    return Peaks(
        freq=f[idx].astype(float),
        mag=heights,
        width=w * df,
        rms=np.sqrt(np.maximum(ms, 0.0)),
        left=left,
        right=right,
        prominence=prom,
    )


def select_peaks(cands: Peaks, n_peaks: int = 3, *, edges: np.ndarray | None = None, order: str = "frequency") -> Peaks:
    """Put candidates into ``n_peaks`` slots.

    Parameters
    ----------
    cands : Peaks
        From :func:`find_psd_peaks`, largest first.
    n_peaks : int
        Number of slots.
    edges : ndarray, shape (n_bands + 1,), optional
        Band edges, Hz (:mod:`pipeline.features.bands`).  Slot ``k`` gets the largest
        candidate inside band ``k``, so a slot follows one mode across runs; bands beyond
        ``n_peaks`` are ignored, slots beyond the bands stay NaN.
    order : {"frequency", "magnitude"}
        Without ``edges``: the ``n_peaks`` largest candidates, ordered by frequency
        (ascending) or by magnitude (descending).

    Returns
    -------
    Peaks
        Exactly ``n_peaks`` entries, NaN where a slot is empty.
    """
    idx = np.full(n_peaks, -1, dtype=int)
    if len(cands) == 0:
        return cands.take(idx)
    if edges is None:
        top = np.arange(min(n_peaks, len(cands)))
        if order == "frequency":
            top = top[np.argsort(cands.freq[top])]
        elif order != "magnitude":
            raise ValueError(f"order must be 'frequency' or 'magnitude', got {order!r}")
        idx[: top.size] = top
        return cands.take(idx)
    edges = np.asarray(edges, dtype=float)
    band = np.searchsorted(edges, cands.freq, side="right") - 1
    for k in range(min(n_peaks, edges.size - 1)):
        inside = np.flatnonzero(band == k)
        if inside.size:
            idx[k] = inside[0]  # candidates are largest first
    return cands.take(idx)
