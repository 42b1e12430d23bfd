"""Conditioning of raw vendor channels (thesis 3.9 intro, 3.7.1, Appendix M).

Plain functions on arrays: unit and direction correction, the IFM low-pass and
resampling onto the true clock, speed pulses to rpm, detection of the IFM anomaly spans
and of ICP saturation, and synchronisation of two streams by cross-correlation.
Spans are ``(t0, t1)`` in s; lags are in samples of the common rate.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
import pandas as pd
from scipy import signal

from pipeline.io.config import AnomalyConfig, SaturationConfig, SyncConfig
from pipeline.io.manifest import unit_factor

G = 9.80665  #: standard gravity, m/s² per g


# ----------------------------------------------------------------------------- units


def to_si(x: np.ndarray, unit: str | None, kind: str, sign: float = 1.0) -> np.ndarray:
    """Scale ``x`` from ``unit`` to SI (m/s², rpm, N) and orient it along the model axis.

    Parameters
    ----------
    x : ndarray
        Values in ``unit``.
    unit : str
        E.g. ``"g"``, ``"m/s²"``, ``"kN"``.
    kind : {'accel', 'speed', 'force'}
    sign : float
        -1 for a sensor facing the negative model axis (the ICP horizontals, thesis 3.4.1).

    Raises
    ------
    KeyError
        Unknown unit for that kind, or a pulse unit (pulses go through :func:`pulse_edges`).
    """
    f = unit_factor(unit, kind)
    if f is None:
        raise KeyError(f"{unit!r} is a pulse unit; convert pulses with pulse_edges/rpm_from_edges")
    return np.asarray(x, dtype=np.float64) * (f * sign)


# ----------------------------------------------------------------------------- resampling


def butter_sos(cutoff_hz: float, order: int, fs: float) -> np.ndarray:
    """Second-order sections of the Butterworth low-pass (thesis: 600 Hz, order 6)."""
    return signal.butter(order, cutoff_hz, btype="low", fs=fs, output="sos")


def lowpass_resample(
    x: np.ndarray,
    fs_in: float,
    fs_out: float,
    *,
    cutoff_hz: float = 600.0,
    order: int = 6,
    t_in: np.ndarray | None = None,
) -> np.ndarray:
    """Zero-phase Butterworth low-pass, then linear interpolation onto a ``fs_out`` grid.

    This is the thesis's IFM recipe (``butter`` + ``filtfilt`` + ``interp1d``) with
    ``fs_in`` the *true* clock, vectorised over channels.

    Parameters
    ----------
    x : ndarray, shape (n,) or (n, c)
        Raw samples.
    fs_in : float
        True sampling rate of ``x``, Hz (99 974 for the VSE002 of Appendix M).
    fs_out : float
        Output rate, Hz.
    t_in : ndarray, shape (n,), optional
        Sample times, s, when not ``k / fs_in`` (missing samples).

    Returns
    -------
    ndarray, shape (m,) or (m, c)
        Samples at ``j / fs_out`` for every ``j / fs_out`` within the input's span.
    """
    x = np.asarray(x, dtype=np.float64)
    one = x.ndim == 1
    if one:
        x = x[:, None]
    n = x.shape[0]
    if n < 2:
        return np.zeros((0,) if one else (0, x.shape[1]))
    sos = butter_sos(cutoff_hz, order, fs_in)
    padlen = min(3 * (2 * len(sos) + 1), n - 1)
    y = signal.sosfiltfilt(sos, x, axis=0, padlen=padlen)
    t_last = (n - 1) / fs_in if t_in is None else float(t_in[-1])
    m = int(np.floor(t_last * fs_out + 1e-9)) + 1
    t_out = np.arange(m) / fs_out
    if t_in is None:
        f = t_out * fs_in
        i0 = np.minimum(np.floor(f).astype(np.int64), n - 2)
        w = (f - i0)[:, None]
        out = y[i0] * (1.0 - w) + y[i0 + 1] * w
    else:
        out = np.column_stack([np.interp(t_out, t_in, y[:, k]) for k in range(y.shape[1])])
    return out[:, 0] if one else out


def regrid(t: np.ndarray, x: np.ndarray, fs: float) -> np.ndarray:
    """Linear interpolation of ``x`` (shape (n,) or (n, c)) sampled at ``t`` onto ``j / fs`` from ``t[0]``."""
    t = np.asarray(t, dtype=np.float64)
    m = int(np.floor((t[-1] - t[0]) * fs + 1e-6)) + 1
    tg = t[0] + np.arange(m) / fs
    if x.ndim == 1:
        return np.interp(tg, t, x)
    return np.column_stack([np.interp(tg, t, x[:, k]) for k in range(x.shape[1])])


# ----------------------------------------------------------------------------- speed


def pulse_edges(
    x: np.ndarray,
    fs: float,
    *,
    threshold_fraction: float = 0.5,
    edge: str = "falling",
    debounce_s: float = 0.004,
    t0: float = 0.0,
) -> np.ndarray:
    """Times of the pick-up's edges, s, interpolated between samples.

    Parameters
    ----------
    x : ndarray, shape (n,)
        Pulse channel (any unit).
    fs : float
        Its true sampling rate, Hz.
    threshold_fraction : float
        Threshold between the channel's min (0) and max (1).
    edge : {'falling', 'rising'}
        Thesis 3.4.1: the weights are down on the falling edge.
    debounce_s : float
        Edges closer than this to the previous one are noise.

    Returns
    -------
    ndarray, shape (k,)
    """
    x = np.asarray(x, dtype=np.float64)
    if x.size < 2:
        return np.zeros(0)
    lo, hi = float(np.min(x)), float(np.max(x))
    if not hi - lo > 1e-9 * max(1.0, abs(hi)):
        return np.zeros(0)
    thr = lo + threshold_fraction * (hi - lo)
    a, b = x[:-1], x[1:]
    k = np.flatnonzero((a >= thr) & (b < thr)) if edge == "falling" else np.flatnonzero((a < thr) & (b >= thr))
    frac = (a[k] - thr) / (a[k] - b[k])
    t = t0 + (k + frac) / fs
    if t.size > 1 and debounce_s > 0:
        keep = np.ones(t.size, dtype=bool)
        last = t[0]
        gaps = np.diff(t)
        if np.any(gaps < debounce_s):  # rare: only then walk the edges
            for i in range(1, t.size):
                if t[i] - last < debounce_s:
                    keep[i] = False
                else:
                    last = t[i]
            t = t[keep]
    return t


def rpm_from_edges(edges: np.ndarray, t: np.ndarray, *, pulses_per_rev: int = 1, max_period_s: float = 1.0) -> np.ndarray:
    """Speed in rpm at times ``t`` from pulse times.

    Each interval between edges gives ``60 / (pulses_per_rev * period)`` at its middle;
    between middles the speed is interpolated linearly. Before the first edge, after
    the last, and inside intervals longer than ``max_period_s`` the speed is 0.

    Examples
    --------
    >>> e = np.arange(0, 10, 1 / 16)        # 16 pulses per second
    >>> float(rpm_from_edges(e, np.array([5.0]))[0])
    960.0
    """
    edges = np.asarray(edges, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64)
    out = np.zeros(t.shape)
    if edges.size < 2:
        return out
    period = np.diff(edges)
    mid = edges[:-1] + period / 2
    rpm = 60.0 / (pulses_per_rev * period)
    rpm[period > max_period_s] = 0.0
    inside = (t >= edges[0]) & (t <= edges[-1])
    out[inside] = np.interp(t[inside], mid, rpm)
    # Inside a long interval the machine is (nearly) at rest.
    idx = np.clip(np.searchsorted(edges, t[inside], side="right") - 1, 0, period.size - 1)
    slow = period[idx] > max_period_s
    vals = out[inside]
    vals[slow] = 0.0
    out[inside] = vals
    return out


# ----------------------------------------------------------------------------- spans


def mask_to_spans(mask: np.ndarray, fs: float, *, margin_s: float = 0.0, merge_gap_s: float = 0.0, t_max: float | None = None) -> list[tuple[float, float]]:
    """Contiguous True runs of ``mask`` (shape (n,)) as ``(t0, t1)`` s, widened and merged."""
    mask = np.asarray(mask, dtype=bool)
    if not mask.any():
        return []
    d = np.diff(np.concatenate([[0], mask.view(np.int8), [0]]))
    starts, stops = np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1
    t_max = (mask.size - 1) / fs if t_max is None else t_max
    spans: list[list[float]] = []
    for a, b in zip(starts, stops):
        t0, t1 = max(0.0, a / fs - margin_s), min(t_max, b / fs + margin_s)
        if spans and t0 - spans[-1][1] <= merge_gap_s:
            spans[-1][1] = max(spans[-1][1], t1)
        else:
            spans.append([t0, t1])
    return [(float(a), float(b)) for a, b in spans]


def _windowed_rms_zcr(x: np.ndarray, w: int, hop: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Short-time RMS (window mean removed) and zero-crossing rate of columns of ``x``.

    Returns centres (sample index), rms (b, c) and crossings per sample (b, c).
    """
    n, c = x.shape
    if n < w:
        return np.zeros(0, dtype=np.int64), np.zeros((0, c)), np.zeros((0, c))
    s1 = np.vstack([np.zeros((1, c)), np.cumsum(x, axis=0)])
    s2 = np.vstack([np.zeros((1, c)), np.cumsum(x * x, axis=0)])
    a = np.arange(0, n - w + 1, hop)
    b = a + w
    mean = (s1[b] - s1[a]) / w
    var = np.maximum((s2[b] - s2[a]) / w - mean**2, 0.0)
    # crossings of the signal about its moving mean
    ma = (s1[np.minimum(np.arange(n) + w // 2, n)] - s1[np.maximum(np.arange(n) - w // 2, 0)])
    ma /= (np.minimum(np.arange(n) + w // 2, n) - np.maximum(np.arange(n) - w // 2, 0))[:, None]
    sgn = np.signbit(x - ma)
    cross = np.vstack([np.zeros((1, c)), np.cumsum(sgn[1:] != sgn[:-1], axis=0)])
    zc = (cross[np.minimum(b, n - 1)] - cross[a]) / w
    return a + w // 2, np.sqrt(var), zc


def _rolling_median(v: np.ndarray, k: int) -> np.ndarray:
    return pd.DataFrame(v).rolling(max(int(k), 1), center=True, min_periods=1).median().to_numpy()


def detect_ifm_anomalies(
    acc: np.ndarray,
    fs: float,
    cfg: AnomalyConfig = AnomalyConfig(),
    *,
    rpm: Sequence[np.ndarray] = (),
    ref: np.ndarray | None = None,
    min_rpm: float = 200.0,
) -> list[tuple[float, float]]:
    """Find the Appendix-M warp events in an IFM stream at ``fs``.

    The events change the signal's amplitude and frequency on every channel of a module
    at once for under a second, and make the pulse-derived speed jump. A short-time
    RMS and zero-crossing rate are compared with their running median (or, when a
    synchronised HBM stream ``ref`` is given, the IFM/HBM ratio with its running median:
    the HBM stream does not show the events, so real transients cancel).

    Parameters
    ----------
    acc : ndarray, shape (n, c)
        IFM accelerations, m/s², at ``fs``.
    fs : float
        Hz.
    rpm : sequence of ndarray, each shape (n,)
        Speeds from the module's pulse channels, rpm.
    ref : ndarray, shape (n, c), optional
        The same channels from an HBM stream, already aligned to ``acc``.

    Returns
    -------
    list of (t0, t1)
        Spans in s (on ``acc``'s time base), widened by ``cfg.margin_s``.
    """
    acc = np.atleast_2d(np.asarray(acc, dtype=np.float64).T).T
    n = acc.shape[0]
    w = max(int(round(cfg.window_s * fs)), 4)
    hop = max(w // 4, 1)
    bad = np.zeros(n, dtype=bool)
    if n >= 2 * w and acc.shape[1]:
        centres, rms, zc = _windowed_rms_zcr(acc, w, hop)
        k = max(int(round(cfg.baseline_s * fs / hop)), 3)
        if ref is not None:
            ref = np.atleast_2d(np.asarray(ref, dtype=np.float64).T).T
            _, rms_r, zc_r = _windowed_rms_zcr(ref[: n], w, hop)
            m = min(len(rms_r), len(rms))
            centres, rms, zc, rms_r, zc_r = centres[:m], rms[:m], zc[:m], rms_r[:m], zc_r[:m]
            loud = rms_r > cfg.min_rms_ms2
            f_rms = rms / np.maximum(rms_r, 1e-12)
            f_zc = (zc + 1e-3) / (zc_r + 1e-3)
        else:
            loud = rms > cfg.min_rms_ms2
            f_rms, f_zc = rms, zc + 1e-3
        b_rms = _rolling_median(np.where(loud, f_rms, np.nan), k)
        b_zc = _rolling_median(np.where(loud & (zc * w >= 6), f_zc, np.nan), k)
        # Zero-crossing rates are only meaningful with a few crossings in the window.
        busy = zc * w >= 6
        with np.errstate(invalid="ignore", divide="ignore"):
            odd_rms = np.abs(np.log(f_rms / b_rms)) > np.log(cfg.rms_ratio)
            odd_zc = (np.abs(np.log(f_zc / b_zc)) > np.log(cfg.zcr_ratio)) & busy
        odd = (odd_rms | odd_zc) & loud & np.isfinite(b_rms)
        vote = odd.mean(axis=1) >= cfg.min_channel_fraction
        for ci in np.flatnonzero(vote):
            c = centres[ci]
            bad[max(c - hop // 2, 0) : min(c + hop // 2 + 1, n)] = True
    for r in rpm:
        r = np.asarray(r, dtype=np.float64)[:n]
        step = max(int(fs * 0.01), 1)
        rs = r[::step]
        base = _rolling_median(rs[:, None], max(int(cfg.baseline_s * fs / step / 4), 3))[:, 0]
        with np.errstate(invalid="ignore", divide="ignore"):
            jump = (np.abs(rs / base - 1.0) > cfg.rpm_jump) & (base > min_rpm)
        for ji in np.flatnonzero(jump):
            bad[ji * step : min((ji + 1) * step, n)] = True
    return mask_to_spans(bad, fs, margin_s=cfg.margin_s, merge_gap_s=cfg.margin_s)


def detect_saturation(x: np.ndarray, fs: float, cfg: SaturationConfig = SaturationConfig()) -> list[tuple[float, float]]:
    """Spans of an ICP channel that are clipped or hit by shock spikes (thesis 3.7.1).

    Flagged: samples at or beyond ``clip_fraction`` of the sensor range; runs of
    ``plateau_min_run`` or more identical samples at the record's extremes (clipping
    at an unknown level); and sample-to-sample jumps above ``spike_k`` times the local
    median jump and above ``spike_min_jump_ms2``. Each span runs on for ``recovery_s``
    (a saturated ICP amplifier takes time to settle).

    Parameters
    ----------
    x : ndarray, shape (n,)
        Acceleration, m/s².
    fs : float
        Hz.

    Returns
    -------
    list of (t0, t1), s
    """
    x = np.asarray(x, dtype=np.float64)
    n = x.size
    if n < 3:
        return []
    bad = np.abs(x) >= cfg.clip_fraction * cfg.range_g * G
    peak = float(np.max(np.abs(x)))
    if peak > 0 and cfg.plateau_min_run >= 2:
        same = np.concatenate([[False], x[1:] == x[:-1]])
        extreme = np.abs(x) >= 0.9 * peak
        run_start = same & extreme
        if run_start.any():
            # a plateau of r identical samples gives r-1 consecutive 'same' flags
            d = np.diff(np.concatenate([[0], run_start.view(np.int8), [0]]))
            s, e = np.flatnonzero(d == 1), np.flatnonzero(d == -1)
            for a, b in zip(s, e):
                if b - a + 1 >= cfg.plateau_min_run:
                    bad[a - 1 : b] = True
    dx = np.abs(np.diff(x))
    w = max(int(cfg.local_window_s * fs), 3)
    local = pd.Series(dx).rolling(w, center=True, min_periods=1).median().to_numpy()
    spike = (dx > cfg.spike_k * np.maximum(local, 1e-12)) & (dx > cfg.spike_min_jump_ms2)
    bad[1:] |= spike
    if not bad.any():
        return []
    # extend each bad run by the recovery time
    rec = int(round(cfg.recovery_s * fs))
    if rec > 0:
        idx = np.flatnonzero(bad)
        ext = np.zeros(n + 1, dtype=np.int64)
        np.add.at(ext, idx, 1)
        np.add.at(ext, np.minimum(idx + rec + 1, n), -1)
        bad = np.cumsum(ext[:n]) > 0
    return mask_to_spans(bad, fs, merge_gap_s=cfg.merge_gap_s)


# ----------------------------------------------------------------------------- sync


def _envelope(x: np.ndarray, w: int) -> np.ndarray:
    """Moving RMS over ``w`` samples of the channel sum of squares, shape (n,)."""
    e = np.sum(np.atleast_2d(x.T).T ** 2, axis=1)
    c = np.concatenate([[0.0], np.cumsum(e)])
    n = e.size
    i = np.arange(n)
    a, b = np.maximum(i - w // 2, 0), np.minimum(i + w // 2 + 1, n)
    return np.sqrt((c[b] - c[a]) / (b - a))


def xcorr_lag(ref: np.ndarray, sig: np.ndarray, max_lag: int, *, center: int | None = None, half_window: int | None = None, around: int = 0,
              candidates: float | None = None) -> tuple[int, float] | tuple[int, float, list[tuple[int, float]]]:
    """Lag of ``sig`` behind ``ref`` by normalised cross-correlation (``scipy.signal.correlate``).

    Parameters
    ----------
    ref, sig : ndarray, shape (n,) or (n, c)
        Same channels, same rate. Correlations of the channels are summed.
    max_lag : int
        Lags searched within ``around ± max_lag`` samples.
    center, half_window : int, optional
        Use only ``ref[center - half_window : center + half_window]`` (an event);
        default the whole record.
    around : int
        Centre of the lag search.
    candidates : float, optional
        Also return every local maximum of the correlation within this much of the best
        one (the best included, best first); more than one means the match is ambiguous.

    Returns
    -------
    lag : int
        ``i_sig - i_ref`` of the best match: negative when ``sig`` leads (its events come
        at smaller indices), the thesis's sign convention.
    peak : float
        Normalised correlation at the lag, in [-1, 1].
    candidates : list of (lag, peak)
        Only when ``candidates`` is given.
    """
    ref = np.atleast_2d(np.asarray(ref, dtype=np.float64).T).T
    sig = np.atleast_2d(np.asarray(sig, dtype=np.float64).T).T
    n_ref = ref.shape[0]
    if center is None or half_window is None:
        a, b = 0, n_ref
    else:
        a, b = max(center - half_window, 0), min(center + half_window, n_ref)
    r = ref[a:b] - ref[a:b].mean(axis=0)
    L = b - a
    if L < 2:
        return (around, 0.0) if candidates is None else (around, 0.0, [])
    lo = a + around - max_lag  # sig index aligned with ref[a] at the smallest lag
    pad_lo = max(0, -lo)
    hi = b + around + max_lag
    pad_hi = max(0, hi - sig.shape[0])
    # Means off before padding, so the padding is neutral rather than a step.
    s = np.pad(sig - sig.mean(axis=0), ((pad_lo, pad_hi), (0, 0)))[lo + pad_lo : hi + pad_lo]
    corr = np.zeros(s.shape[0] - L + 1)
    for k in range(r.shape[1]):
        corr += signal.correlate(s[:, k], r[:, k], mode="valid", method="auto")
    e_s = np.concatenate([[0.0], np.cumsum(np.sum(s**2, axis=1))])
    energy = np.sqrt(np.sum(r**2) * np.maximum(e_s[L:] - e_s[:-L], 1e-300))
    ncc = corr / np.where(energy > 0, energy, np.inf)
    lags = around + np.arange(ncc.size) - max_lag
    k = int(np.argmax(ncc))
    if candidates is None:
        return int(lags[k]), float(ncc[k])
    # Local maxima within ``candidates`` of the best: a periodic signal (steady running)
    # matches as well one revolution off, so more than one means the lag is ambiguous.
    pk, _ = signal.find_peaks(np.concatenate([[-np.inf], ncc, [-np.inf]]))
    pk = pk - 1
    near = pk[ncc[pk] >= ncc[k] - candidates]
    near = near[np.argsort(-ncc[near], kind="stable")]
    return int(lags[k]), float(ncc[k]), [(int(lags[i]), float(ncc[i])) for i in near]


def estimate_lag(ref: np.ndarray, sig: np.ndarray, fs: float, cfg: SyncConfig = SyncConfig()) -> tuple[int, float, float]:
    """Lag of ``sig`` behind ``ref`` on the strongest event (thesis 3.9 step 3).

    A coarse lag comes from the changes of the log envelopes over the whole record
    (unambiguous even when the signals are periodic, good to about the 0.25 s envelope
    window); it is refined, within that window, on the raw signals in a window of
    ``± event_window_s`` around the largest change of the reference's envelope (an
    impact, a resonance passage, a start or a stop).

    Returns
    -------
    lag : int
        Samples; negative when ``sig`` leads ``ref``.
    peak : float
        Normalised correlation of the refined match.
    t_event : float
        Time of the event in ``ref``, s.
    """
    ref = np.atleast_2d(np.asarray(ref, dtype=np.float64).T).T
    sig = np.atleast_2d(np.asarray(sig, dtype=np.float64).T).T
    max_lag = int(round(cfg.max_lag_s * fs))
    # Envelopes over a few forcing cycles: shorter ones ripple at twice the forcing rate.
    w = max(int(0.25 * fs), 3)
    env_r, env_s = _envelope(ref, w), _envelope(sig, w)
    n = env_r.size
    i = np.arange(n)

    def rise(env):  # change of the level over +-w, in log: start, run-up, resonances, stop
        lv = np.log(env + 1e-3 * max(float(env.max(initial=0.0)), 1e-300))
        return lv[np.minimum(np.arange(env.size) + w, env.size - 1)] - lv[np.maximum(np.arange(env.size) - w, 0)]

    # Not the envelopes themselves: those are mostly the steady plateau, whose correlation
    # is flat over seconds, so the maximum lands wherever the unequal record lengths and
    # the IFM's own anomalies (louder spans the reference lacks) push it, often more than
    # the refinement's +-0.1 s off, which then locks onto a revolution alias.
    coarse, _ = xcorr_lag(rise(env_r), rise(env_s), max_lag)
    change = np.abs(env_r[np.minimum(i + w, n - 1)] - env_r[np.maximum(i - w, 0)])
    hw = int(round(cfg.event_window_s * fs))
    # Only events that the other stream recorded too (it may start later or end earlier).
    both = (i + coarse - hw >= 0) & (i + coarse + hw < sig.shape[0]) & (i - hw >= 0) & (i + hw < n)
    if both.any():
        change = np.where(both, change, -1.0)
    center = int(np.argmax(change))
    # The coarse lag is only good to about the envelope window: search all of it.
    lag, peak = xcorr_lag(ref, sig, max(w, int(0.1 * fs), 8), center=center, half_window=hw, around=coarse)
    return lag, peak, center / fs


def shift_to(x: np.ndarray, lag: int, n_out: int) -> tuple[np.ndarray, np.ndarray]:
    """Move ``x`` so its sample ``i`` lands on output ``i - lag``; zero-pad, trim to ``n_out``.

    Returns the shifted array (shape (n_out,) + x.shape[1:]) and a boolean mask, True
    where the output was padded (no data).
    """
    out = np.zeros((n_out,) + x.shape[1:], dtype=np.float64)
    pad = np.ones(n_out, dtype=bool)
    j0 = max(0, -lag)
    i0 = j0 + lag
    m = max(0, min(n_out - j0, x.shape[0] - i0))
    if m > 0:
        out[j0 : j0 + m] = x[i0 : i0 + m]
        pad[j0 : j0 + m] = False
    return out, pad


def clock_from_pulses(edges_assumed_s: np.ndarray, ref_edges_s: np.ndarray, assumed_clock_hz: float, *,
                      steady_tol: float = 0.02, min_intervals: int = 20) -> float | None:
    """True sample clock of a stream, from its speed pulses and a reference stream's.

    A module whose clock runs at ``f`` Hz while the file claims ``assumed_clock_hz`` stamps a
    revolution of true period ``T`` as ``T f / assumed``.  The pick-up of the same motor in a
    stream on a trusted clock (the HBM QuantumX) gives ``T``, so
    ``f = assumed * T_stamped / T``.  Periods are the mean of the steady-running intervals
    (within ``steady_tol`` of the median), which both streams share.

    Parameters
    ----------
    edges_assumed_s : ndarray
        Pulse times of the stream with the doubtful clock, s on the assumed clock.
    ref_edges_s : ndarray
        Pulse times of the same pick-up signal on the reference clock, s.
    assumed_clock_hz : float
        The clock the first stream was read with.

    Returns
    -------
    float or None
        Estimated clock in Hz, or None with too few steady intervals in either stream.
    """
    def steady_period(edges):
        d = np.diff(np.asarray(edges, dtype=float))
        d = d[d > 0]
        if d.size < min_intervals:
            return None
        keep = np.abs(d / np.median(d) - 1.0) < steady_tol
        return float(d[keep].mean()) if keep.sum() >= min_intervals else None

    p_stream, p_ref = steady_period(edges_assumed_s), steady_period(ref_edges_s)
    if p_stream is None or p_ref is None:
        return None
    return float(assumed_clock_hz * p_stream / p_ref)
