"""Operating deflection shapes at the run-up and run-down resonances (frequency domain decomposition).

The PSD features are auto-spectra: how much each channel moves at its own peaks.  They
lose which corners move *together*, and that is what places a fault: a softer or stiffer
isolator tilts every rigid-body mode shape towards or away from its corner, with a
left/right, front/back and diagonal (twist) pattern that material build-up and hot
elastomers, which act on all four corners alike, do not make.  On the twin, adding the
true mode shapes at the corners to the HGB locator's inputs lifts the hold-out macro-F1
from 0.89 to 0.97 and the 8-12 % faults from 0.56 to 0.86 correct; the PSD peaks held
the frequencies but not the shapes.

Frequency domain decomposition (Brincker, Zhang & Andersen 2001): the cross-spectral
density matrix ``G(f)`` of the sensor channels, by the Welch recipe of the PSD features
(segments, window, detrend and density scaling of :func:`scipy.signal.csd`, from one
complex :func:`scipy.signal.spectrogram`); its largest eigenvalue ``s1(f)``
peaks at the modes, and the eigenvector there is the deflection shape.  The peaks of
``s1`` (displacement-scaled like the PSDs) are found and slotted by
:func:`~pipeline.features.psd.find_psd_peaks` / :func:`~pipeline.features.psd.select_peaks`.
Written by hand: scipy gives the spectra and numpy the eigendecomposition.  pyOMA2, the
maintained operational-modal-analysis package, runs FDD on a setup object per record with
its own spectra and peak selection (interactive, or at given frequencies); here the shapes
must sit at the peaks the PSD features pick, with their Welch recipe, per phase and for
every one of 24 000 simulated runs, which is one ``spectrogram`` and one ``eigvalsh`` call.
"""

from __future__ import annotations

import numpy as np
from scipy import signal

from pipeline.features.psd import MM2, Peaks, decimated_welch_args, find_psd_peaks, select_peaks


def cross_spectral_matrix(
    x: np.ndarray,
    fs: float,
    *,
    nperseg: int = 2048,
    noverlap: int | None = None,
    nfft: int = 8192,
    window: str = "hann",
    decimate: int = 1,
) -> tuple[np.ndarray, np.ndarray]:
    """Cross-spectral density matrix of ``n`` channels by Welch's method.

    Parameters
    ----------
    x : ndarray, shape (n_samples, n_channels)
        Signals (any unit U; here accelerations in m/s²), time along axis 0.
    fs : float
        Sampling rate, Hz.
    nperseg, noverlap, nfft, window, decimate
        As :func:`~pipeline.features.psd.welch_displacement_psd` (``noverlap`` defaults
        to 75 % of ``nperseg``; ``decimate`` keeps block duration and grid).

    Returns
    -------
    f : ndarray, shape (nf,)
        Frequencies, Hz.
    G : ndarray, shape (nf, n_channels, n_channels), complex
        ``G[k, i, j]`` = CSD of channel ``i`` with channel ``j`` (U²/Hz, density
        scaling), Hermitian in ``(i, j)``; the diagonal is the channels' PSDs.
    """
    x = np.asarray(x)
    if x.ndim != 2:
        raise ValueError(f"x must be (n_samples, n_channels), got shape {x.shape}")
    x, fs, nperseg, noverlap, nfft = decimated_welch_args(x, fs, nperseg, noverlap, nfft, decimate, axis=0)
    # scipy.signal.csd takes two FFTs per channel pair (2 n² for the matrix); the complex
    # spectrogram, with csd's segments, detrend, window and density scaling, takes n.  What
    # is left of Welch's recipe is its mean over the segments and the one-sided doubling.
    f, _, S = signal.spectrogram(x, fs, window=window, nperseg=nperseg, noverlap=noverlap, nfft=nfft,
                                 detrend="constant", scaling="density", mode="complex", axis=0)
    G = np.einsum("fit,fjt->fij", S.conj(), S) / S.shape[-1]
    G[1:-1 if nfft % 2 == 0 else None] *= 2.0  # DC and (even nfft) Nyquist are not doubled
    return f, G


def first_singular(G: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Largest singular value and its vector of each CSD matrix (FDD).

    ``G`` is Hermitian positive semi-definite, so its singular values are its
    eigenvalues and :func:`numpy.linalg.eigh` does the work.

    Parameters
    ----------
    G : ndarray, shape (nf, n, n), complex

    Returns
    -------
    s1 : ndarray, shape (nf,)
        Largest singular value (U²/Hz).
    u1 : ndarray, shape (nf, n), complex
        Its unit vector.
    """
    w, V = np.linalg.eigh(G)
    return w[:, -1], V[:, :, -1]


def real_shape(u: np.ndarray) -> np.ndarray:
    """A complex deflection shape as a signed real one, largest component +1.

    The shape is turned so its largest component is real and positive, and the real
    parts are kept: a lightly damped mode's components are in or out of phase, so the
    signs say which corners move together.  NaN components stay NaN.

    Parameters
    ----------
    u : ndarray, shape (n,), complex

    Returns
    -------
    ndarray, shape (n,), float
        In ``[-1, 1]``; all NaN when ``u`` has no finite non-zero component.
    """
    u = np.asarray(u, dtype=complex)
    a = np.where(np.isfinite(u), np.abs(u), -1.0)
    k = int(np.argmax(a))
    if a[k] <= 0:
        return np.full(u.shape, np.nan)
    return (u * np.exp(-1j * np.angle(u[k]))).real / a[k]


def fdd_peaks(
    x: np.ndarray,
    fs: float,
    *,
    n_peaks: int = 4,
    nperseg: int = 2048,
    noverlap: int | None = None,
    nfft: int = 8192,
    window: str = "hann",
    decimate: int = 1,
    search_band: tuple[float, float] = (1.5, 20.0),
    width_ratio: float = 1.0 / np.sqrt(2.0),
    min_rel_prominence: float = 0.01,
    n_candidates: int = 8,
    order: str = "frequency",
) -> tuple[Peaks, np.ndarray, dict]:
    """Peaks of the first singular value spectrum and the deflection shape at each.

    Parameters
    ----------
    x : ndarray, shape (n_samples, n_channels)
        Accelerations, m/s².
    fs : float
        Sampling rate, Hz.
    n_peaks : int
        Slots kept (by :func:`~pipeline.features.psd.select_peaks`, ``order``).
    nperseg, noverlap, nfft, window, decimate
        Welch recipe (:func:`cross_spectral_matrix`).
    search_band, width_ratio, min_rel_prominence, n_candidates
        Peak picking (:func:`~pipeline.features.psd.find_psd_peaks`).

    Returns
    -------
    peaks : Peaks
        ``n_peaks`` slots of the displacement-scaled ``s1`` (mm²/Hz, like the PSDs);
        empty slots NaN.
    shapes : ndarray, shape (n_peaks, n_channels)
        Signed real shape (:func:`real_shape`) at each slot's frequency bin; NaN rows for
        empty slots.
    spectrum : dict
        ``{"f": f, "s1": displacement s1}`` for plots.
    """
    f, G = cross_spectral_matrix(x, fs, nperseg=nperseg, noverlap=noverlap, nfft=nfft, window=window,
                                 decimate=decimate)
    # Only the values everywhere (the peak search needs the whole spectrum), vectors at the peaks.
    s1 = np.linalg.eigvalsh(G)[:, -1]
    scale = np.zeros_like(f)
    scale[1:] = MM2 / (2.0 * np.pi * f[1:]) ** 4
    sd = s1 * scale
    cands = find_psd_peaks(f, sd, search_band=search_band, width_ratio=width_ratio,
                           min_rel_prominence=min_rel_prominence, n_candidates=n_candidates)
    sel = select_peaks(cands, n_peaks, order=order)
    shapes = np.full((n_peaks, x.shape[1]), np.nan)
    df = f[1] - f[0]
    found = np.flatnonzero(np.isfinite(sel.freq))
    if found.size:
        _, u1 = first_singular(G[np.rint((sel.freq[found] - f[0]) / df).astype(int)])
        for k, u in zip(found, u1):
            shapes[k] = real_shape(u)
    return sel, shapes, {"f": f, "s1": sd}
