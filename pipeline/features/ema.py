"""Experimental modal analysis from hammer impacts (thesis 3.9.1).

FRFs
    H1 estimator (all noise assumed on the response) with Welch averaging over impact
    records, the exponential window of the thesis applied to force and response, plus
    coherence; receptance (displacement per force) and accelerance (acceleration per
    force) as MATLAB's ``modalfrf``.

Modal identification
    Poles of increasing model order by sdypy-EMA's LSCF (or LSCE), a stabilisation
    diagram, physical poles picked where frequency and damping stay within tolerance over
    enough orders, fitted separately in [1, 25] Hz (rigid-body modes) and [25, 100] Hz
    (flexible modes); residues by sdypy-EMA's LSFD give mode shapes and the synthesised
    FRFs.  The exponential window adds a known decay ``1/τ`` to every pole, which is
    taken off the identified damping.

    LSCF is the default: on the zoomed, band-limited receptance the library's LSCE
    (which turns the band into an impulse response) returns biased poles, while LSCF
    reproduces known systems to < 0.1 % in frequency (see ``tests/features``).

Correlation criteria
    AutoMAC
        ``MAC_ij = |φ_iᴴ φ_j|² / ((φ_iᴴ φ_i)(φ_jᴴ φ_j))``, between the modes of one set;
        1 on the diagonal, off-diagonal values near 0 mean distinguishable modes.
    CSAC (cross signature assurance criterion)
        For each response ``o``: ``|H_oᴴ Ĥ_o|² / ((H_oᴴ H_o)(Ĥ_oᴴ Ĥ_o))`` over the fit
        band, with ``H_o`` the measured and ``Ĥ_o`` the synthesised FRF: shape agreement,
        insensitive to scale, in [0, 1].
    CSF (cross signature scale factor)
        ``2 |H_oᴴ Ĥ_o| / (H_oᴴ H_o + Ĥ_oᴴ Ĥ_o)``: also 1 only when the amplitudes agree,
        in [0, 1].
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy import signal

from pipeline.features.config import EMAConfig, FeatureConfig

# ----------------------------------------------------------------------------- FRFs


def exponential_window(M: int, final: float = 0.001) -> tuple[np.ndarray, float]:
    """The thesis's exponential window: 1 at the start, ``final`` at the end.

    ``tau = -(M - 1) / ln(final)``; ``scipy.signal.windows.exponential(M, 0, tau, False)``.

    Returns
    -------
    w : ndarray, shape (M,)
    tau : float
        Decay constant in samples (divide by fs for seconds).
    """
    tau = -(M - 1) / np.log(final)
    return signal.windows.exponential(M, 0, tau, False), float(tau)


@dataclass(frozen=True)
class FRF:
    """H1 frequency response functions of one reference (the hammer) to many responses.

    Attributes
    ----------
    f : ndarray, shape (nf,)
        Hz.
    receptance : ndarray, shape (nf, n_out), complex
        m/N.
    accelerance : ndarray, shape (nf, n_out), complex
        (m/s²)/N.
    coherence : ndarray, shape (nf, n_out)
        Ordinary coherence in [0, 1].
    tau_s : float
        Exponential-window decay constant, s (``inf`` without the window).
    n_records : int
        Impact records averaged.
    """

    f: np.ndarray
    receptance: np.ndarray
    accelerance: np.ndarray
    coherence: np.ndarray
    tau_s: float
    n_records: int


def impact_starts(force: np.ndarray, fs: float, *, threshold: float = 0.1, pretrigger_s: float = 0.01,
                  min_gap_s: float = 0.5) -> np.ndarray:
    """Sample indices where impact records begin (``pretrigger_s`` before each blow).

    An impact is a rise of the force above ``threshold`` times its maximum; rises within
    ``min_gap_s`` of the previous one (double hits, ringing) belong to it.
    """
    force = np.asarray(force, dtype=float)
    above = force >= threshold * np.max(np.abs(force))
    rises = np.flatnonzero(above[1:] & ~above[:-1]) + 1
    if above[0]:
        rises = np.concatenate(([0], rises))
    keep, last = [], -np.inf
    for r in rises:
        if r - last >= min_gap_s * fs:
            keep.append(r)
            last = r
    return np.maximum(np.asarray(keep, dtype=int) - int(round(pretrigger_s * fs)), 0)


def frf_h1(
    force: np.ndarray,
    response: np.ndarray,
    fs: float,
    *,
    nperseg: int,
    window: str | np.ndarray = "exponential",
    window_final: float = 0.001,
    sensor: str = "acc",
) -> FRF:
    """H1 FRFs averaged over consecutive records of ``nperseg`` samples (no overlap).

    ``H1 = G_fy / G_ff`` with the cross and auto spectra from :func:`scipy.signal.csd` and
    :func:`scipy.signal.welch` (no detrending: an impact record is not stationary).

    Parameters
    ----------
    force : ndarray, shape (n,)
        Hammer force, N, one impact at the start of each record.
    response : ndarray, shape (n,) or (n, n_out)
        Responses: accelerations (m/s², ``sensor="acc"``) or displacements (m, ``"disp"``).
    fs : float
        Hz.
    nperseg : int
        Record length, samples (the window length of MATLAB's ``modalfrf``).
    window : "exponential", "rect" or ndarray
        The thesis's exponential window, none, or any window of length ``nperseg``.
    window_final : float
        End value of the exponential window.
    sensor : {"acc", "disp"}

    Returns
    -------
    FRF
    """
    force = np.asarray(force, dtype=float)
    y = np.asarray(response, dtype=float)
    if y.ndim == 1:
        y = y[:, None]
    tau_s = np.inf
    if isinstance(window, str) and window == "exponential":
        w, tau = exponential_window(nperseg, window_final)
        tau_s = tau / fs
    elif isinstance(window, str) and window in ("rect", "boxcar"):
        w = np.ones(nperseg)
    else:
        w = np.asarray(window, dtype=float)
    kw = dict(fs=fs, window=w, nperseg=nperseg, noverlap=0, detrend=False)
    f, Pfy = signal.csd(force[:, None], y, axis=0, **kw)
    _, Pff = signal.welch(force, **kw)
    _, Pyy = signal.welch(y, axis=0, **kw)
    with np.errstate(divide="ignore", invalid="ignore"):
        H = Pfy / Pff[:, None]
        coh = np.abs(Pfy) ** 2 / (Pff[:, None] * Pyy)
    om2 = (2 * np.pi * f[:, None]) ** 2
    if sensor == "acc":
        acc = H
        rec = np.zeros_like(H)
        rec[1:] = -H[1:] / om2[1:]
    elif sensor == "disp":
        rec, acc = H, -om2 * H
    else:
        raise ValueError(f"sensor must be 'acc' or 'disp', got {sensor!r}")
    n_rec = (force.size - nperseg) // nperseg + 1
    return FRF(f, rec, acc, np.nan_to_num(coh), float(tau_s), int(n_rec))


def hammer_frf(force: np.ndarray, response: np.ndarray, fs: float, cfg: EMAConfig | None = None) -> FRF:
    """Cut a hammer record into impact records and compute :func:`frf_h1`.

    With ``cfg.record_s`` the records are that long, starting ``pretrigger_s`` before
    each impact; without it, the spacing of the impacts (or the whole record for one
    impact) sets the length.
    """
    cfg = cfg or EMAConfig()
    force = np.asarray(force, dtype=float)
    y = np.asarray(response, dtype=float)
    y = y[:, None] if y.ndim == 1 else y
    starts = impact_starts(force, fs, threshold=cfg.impact_threshold, pretrigger_s=cfg.pretrigger_s)
    if starts.size == 0:
        raise ValueError("no impact found in the force channel")
    if cfg.record_s is not None:
        M = int(round(cfg.record_s * fs))
    elif starts.size > 1:
        M = int(np.min(np.diff(starts)))
    else:
        M = force.size - starts[0]
    starts = starts[starts + M <= force.size]
    if starts.size == 0:
        raise ValueError(f"no complete impact record of {M} samples")
    idx = (starts[:, None] + np.arange(M)[None, :]).ravel()
    return frf_h1(force[idx], y[idx], fs, nperseg=M, window="exponential", window_final=cfg.window_final)


# ----------------------------------------------------------------- modal identification


@dataclass
class Stabilisation:
    """Stabilisation diagram: every pole of every model order.

    Attributes
    ----------
    order : ndarray, shape (n_poles,)
        Model order index of each pole (1 = lowest order computed).
    freq : ndarray
        Hz (window-corrected).
    damping : ndarray
        Damping ratio (window-corrected).
    stable : ndarray of bool
        Frequency and damping within tolerance of a pole of the previous order.
    """

    order: np.ndarray
    freq: np.ndarray
    damping: np.ndarray
    stable: np.ndarray


@dataclass
class ModalFit:
    """Identified modes of one fit range.

    Attributes
    ----------
    freq : ndarray, shape (n_modes,)
        Natural frequencies, Hz.
    damping : ndarray, shape (n_modes,)
        Damping ratios, window decay removed.
    shapes : ndarray, shape (n_out, n_modes)
        Real mode shapes, unit norm, largest component positive.
    residues : ndarray, shape (n_out, n_modes), complex
        LSFD modal constants (receptance).
    f_fit : ndarray, shape (nf_fit,)
        Hz, the fit band.
    frf_measured, frf_fit : ndarray, shape (nf_fit, n_out), complex
        Measured and synthesised receptance in the band.
    stab : Stabilisation
    fit_range : (float, float)
    """

    freq: np.ndarray
    damping: np.ndarray
    shapes: np.ndarray
    residues: np.ndarray
    f_fit: np.ndarray
    frf_measured: np.ndarray
    frf_fit: np.ndarray
    stab: Stabilisation
    fit_range: tuple[float, float]
    auto_mac: np.ndarray = field(init=False)
    csac: np.ndarray = field(init=False)
    csf: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.auto_mac = auto_mac(self.shapes) if self.shapes.size else np.zeros((0, 0))
        self.csac = csac(self.frf_measured, self.frf_fit)
        self.csf = csf(self.frf_measured, self.frf_fit)


def _correct(poles: np.ndarray, tau_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Frequency (Hz) and damping ratio of poles with the window decay ``1/τ`` removed."""
    sigma = -poles.real - (0.0 if not np.isfinite(tau_s) else 1.0 / tau_s)
    wd = np.abs(poles.imag)
    wn = np.sqrt(wd**2 + sigma**2)
    return wn / (2 * np.pi), sigma / np.where(wn > 0, wn, np.inf)


def _pick(orders, f, z, stable, *, tol_freq: float, min_stable: int) -> list[np.ndarray]:
    """Group stable poles by frequency; groups stable over >= ``min_stable`` orders."""
    idx = np.flatnonzero(stable)
    if idx.size == 0:
        return []
    idx = idx[np.argsort(f[idx])]
    groups, cur = [], [idx[0]]
    for a, b in zip(idx[:-1], idx[1:]):
        if f[b] - f[a] <= 2 * tol_freq * f[a]:
            cur.append(b)
        else:
            groups.append(np.asarray(cur))
            cur = [b]
    groups.append(np.asarray(cur))
    return [g for g in groups if np.unique(orders[g]).size >= min_stable]


def identify_modes(
    f: np.ndarray,
    receptance: np.ndarray,
    fit_range: tuple[float, float],
    *,
    tau_s: float = np.inf,
    cfg: EMAConfig | None = None,
) -> ModalFit:
    """Modes in ``fit_range`` from receptance FRFs, with a stabilisation diagram.

    Parameters
    ----------
    f : ndarray, shape (nf,)
        Uniform grid from 0 Hz, Hz.
    receptance : ndarray, shape (nf, n_out), complex
        m/N (e.g. :attr:`FRF.receptance`).
    fit_range : (float, float)
        Hz.
    tau_s : float
        Exponential-window decay constant, s; ``inf`` if none was used.
    cfg : EMAConfig
        Method, maximum order, stability tolerances, damping limit.

    Returns
    -------
    ModalFit
        Modes sorted by frequency; one per pole group stable over ``min_stable`` orders.
    """
    from sdypy import EMA
    from sdypy.EMA.EMA import LSFD

    cfg = cfg or EMAConfig()
    H = np.asarray(receptance)
    H = H[:, None] if H.ndim == 1 else H
    lo, hi = fit_range
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = EMA.Model(frf=H.T, freq=f, lower=lo, upper=hi, pol_order_high=int(cfg.max_order),
                          frf_form="receptance")
        model.get_poles(method=cfg.method, show_progress=False)
    rows = []
    prev_f = prev_z = None
    for k, poles in enumerate(model.all_poles, start=1):
        poles = np.asarray(poles)
        poles = poles[poles.imag > 0]
        fk, zk = _correct(poles, tau_s)
        ok = (fk >= lo) & (fk <= hi) & (zk > 0) & (zk < cfg.max_damping)
        poles, fk, zk = poles[ok], fk[ok], zk[ok]
        stab = np.zeros(fk.size, dtype=bool)
        if prev_f is not None and prev_f.size and fk.size:
            df = np.abs(fk[:, None] - prev_f[None, :]) / fk[:, None]
            dz = np.abs(zk[:, None] - prev_z[None, :]) / zk[:, None]
            stab = ((df < cfg.tol_freq) & (dz < cfg.tol_damping)).any(axis=1)
        rows.append((np.full(fk.size, k), fk, zk, stab, poles))
        prev_f, prev_z = fk, zk
    orders = np.concatenate([r[0] for r in rows]) if rows else np.empty(0)
    fa = np.concatenate([r[1] for r in rows]) if rows else np.empty(0)
    za = np.concatenate([r[2] for r in rows]) if rows else np.empty(0)
    sa = np.concatenate([r[3] for r in rows]) if rows else np.empty(0, bool)
    pa = np.concatenate([r[4] for r in rows]) if rows else np.empty(0, complex)
    stab = Stabilisation(orders, fa, za, sa)
    groups = _pick(orders, fa, za, sa, tol_freq=cfg.tol_freq, min_stable=cfg.min_stable)
    # The highest-order member of each group: the most converged estimate.
    chosen = np.array([g[np.argmax(orders[g])] for g in groups], dtype=int)
    band = (f >= lo) & (f <= hi)
    i0, i1 = np.flatnonzero(band)[[0, -1]]
    if chosen.size == 0:
        empty = np.zeros((H.shape[1], 0))
        return ModalFit(np.empty(0), np.empty(0), empty, empty.astype(complex), f[band], H[band],
                        np.zeros_like(H[band]), stab, fit_range)
    poles = pa[chosen]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        A, Hrec, _, _ = LSFD(poles, H.T, f, True, True, i0, i1 + 1, "receptance")
    fn, zn = fa[chosen], za[chosen]
    shapes = _normal_shapes(A)
    order = np.argsort(fn)
    return ModalFit(fn[order], zn[order], shapes[:, order], A[:, order], f[band], H[band], Hrec.T[band],
                    stab, fit_range)


def _normal_shapes(A: np.ndarray) -> np.ndarray:
    """Real mode shapes from complex residues: rotate to the most-real phase, unit norm."""
    out = np.zeros(A.shape)
    for j in range(A.shape[1]):
        a = A[:, j]
        # The rotation maximising the real part's norm: half the angle of Σ a².
        phi = 0.5 * np.angle(np.sum(a * a))
        r = (a * np.exp(-1j * phi)).real
        n = np.linalg.norm(r)
        r = r / n if n > 0 else r
        out[:, j] = r * np.sign(r[np.argmax(np.abs(r))])
    return out


def auto_mac(shapes: np.ndarray) -> np.ndarray:
    """AutoMAC of a mode set, shape (n_modes, n_modes); see the module docstring."""
    P = np.asarray(shapes)
    num = np.abs(P.conj().T @ P) ** 2
    d = np.real(np.sum(P.conj() * P, axis=0))
    return num / np.outer(d, d)


def csac(measured: np.ndarray, synthesised: np.ndarray) -> np.ndarray:
    """CSAC per response, shape (n_out,); FRFs shaped (nf, n_out).  See module docstring."""
    Hm, Hs = np.asarray(measured), np.asarray(synthesised)
    num = np.abs(np.sum(Hm.conj() * Hs, axis=0)) ** 2
    den = np.sum(np.abs(Hm) ** 2, axis=0) * np.sum(np.abs(Hs) ** 2, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(den > 0, num / den, np.nan)


def csf(measured: np.ndarray, synthesised: np.ndarray) -> np.ndarray:
    """CSF per response, shape (n_out,); FRFs shaped (nf, n_out).  See module docstring."""
    Hm, Hs = np.asarray(measured), np.asarray(synthesised)
    num = 2 * np.abs(np.sum(Hm.conj() * Hs, axis=0))
    den = np.sum(np.abs(Hm) ** 2, axis=0) + np.sum(np.abs(Hs) ** 2, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(den > 0, num / den, np.nan)


# ------------------------------------------------------------------------ features


@dataclass
class EMAResult:
    """Hammer-test features (``values``, ``reasons``) and what they came from (``details``)."""

    values: dict[str, float]
    reasons: dict[str, str]
    details: dict


def ema_features(m, cfg: FeatureConfig | None = None) -> EMAResult:
    """``ema.rbmN.*`` and ``ema.flexN.*`` features of a hammer measurement.

    The ``force`` channel (N) against every sensor channel present (m/s²); rigid-body
    modes from ``cfg.ema.rbm_range``, flexible ones from ``cfg.ema.flex_range``, each
    slot filled in ascending frequency, NaN with a reason when fewer modes are found.
    """
    from pipeline.features.dictionary import ema_columns
    from pipeline.names import FORCE_CHANNEL, SENSOR_CHANNELS

    cfg = cfg or FeatureConfig()
    ec = cfg.ema
    values = {c: np.nan for c in ema_columns(ec.n_rbm_modes, ec.n_flex_modes)}
    reasons: dict[str, str] = {}
    details: dict = {}
    chans = [c for c in SENSOR_CHANNELS if c in m.data.columns and not m.bad_mask(c).any()]
    if not chans:
        reasons["ema"] = "no usable sensor channel in the hammer record"
        return EMAResult(values, reasons, details)
    force = m.data[FORCE_CHANNEL].to_numpy(dtype=float)
    if m.bad_mask(FORCE_CHANNEL).any() or not np.isfinite(force).all():
        reasons["ema"] = "force channel flagged or non-finite"
        return EMAResult(values, reasons, details)
    try:
        frf = hammer_frf(force, m.data[chans].to_numpy(dtype=float), m.fs, ec)
    except ValueError as exc:
        reasons["ema"] = str(exc)
        return EMAResult(values, reasons, details)
    details["frf"], details["channels"] = frf, chans
    for kind, rng, n in (("rbm", ec.rbm_range, ec.n_rbm_modes), ("flex", ec.flex_range, ec.n_flex_modes)):
        if n == 0:
            continue
        fit = identify_modes(frf.f, frf.receptance, rng, tau_s=frf.tau_s, cfg=ec)
        details[kind] = fit
        for k in range(n):
            slot = f"ema.{kind}{k + 1}"
            if k < fit.freq.size:
                values[f"{slot}.freq"] = float(fit.freq[k])
                values[f"{slot}.damping"] = float(fit.damping[k])
            else:
                reasons[slot] = f"only {fit.freq.size} stable mode(s) in {rng[0]:g}-{rng[1]:g} Hz"
    return EMAResult(values, reasons, details)
