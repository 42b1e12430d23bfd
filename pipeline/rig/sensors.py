"""Sensor and DAQ models of the virtual rig (thesis 3.4, 3.5, 3.7.1, Appendix D Tables 17, 18, 20).

Plain functions over arrays.  Inputs are true corner accelerations in m/s² along the model
axes; outputs are what each sensor family writes, in g (or V for the pick-ups).

- ICP (PCB, QuantumX): 1 mg RMS noise, AC-coupled with a 0.33 Hz high-pass, ±50 g range;
  on coil springs glued straight onto the bracket (no wooden block) the spring cups'
  impulsive shock waves during the RBM sweeps saturate the amplifier (3.7.1).  The
  horizontal ICPs face −x (3.4.1): their output is the negative of the x acceleration.
- Dysinet DA 2202-050 (MEMS, QuantumX): DC-coupled (0–400 Hz), gravity calibrated out
  with a residual calibration offset and gain error per axis, ~0.05 g RMS noise.
- IFM VSA004 (VSE002): ~0.03 g RMS noise, 1 Hz high-pass, ±25 g, 16-bit counts; the
  module's clock and Appendix-M events are made by :func:`pipeline.io.ifm.write_ifm`.
- IGW200 pick-ups: one pulse per revolution, falling edge at the weights' bottom position.
"""

from __future__ import annotations

import numpy as np
import scipy.signal

G = 9.80665


def highpass(x: np.ndarray, fs: float, fc: float, order: int = 1) -> np.ndarray:
    """Causal Butterworth high-pass along axis 0 (what an AC-coupled amplifier does)."""
    if fc <= 0:
        return x
    sos = scipy.signal.butter(order, fc, btype="highpass", fs=fs, output="sos")
    return scipy.signal.sosfilt(sos, x, axis=0)


def lowpass(x: np.ndarray, fs: float, fc: float, order: int = 2) -> np.ndarray:
    if fc <= 0 or fc >= 0.5 * fs:
        return x
    sos = scipy.signal.butter(order, fc, btype="lowpass", fs=fs, output="sos")
    return scipy.signal.sosfilt(sos, x, axis=0)


def shock_events(rpm: np.ndarray, fs: float, rng: np.random.Generator, *, rate_hz: float = 6.0,
                 rpm_band: tuple[float, float] = (60.0, 420.0), n_channels: int = 8,
                 peak_g: tuple[float, float] = (40.0, 160.0), ring_hz: float = 170.0, decay_s: float = 0.006) -> np.ndarray:
    """Impulsive shock waves of coil springs knocking on their cups, in g, shape (n, n_channels).

    Events arrive as a Poisson process of ``rate_hz`` while the speed is inside
    ``rpm_band`` (the erratic sweep through the rigid-body modes, start and stop), each
    a decaying ring at ``ring_hz`` seen on every channel with a random gain.
    """
    n = rpm.size
    out = np.zeros((n, n_channels))
    inside = (rpm > rpm_band[0]) & (rpm < rpm_band[1])
    p = rate_hz / fs
    idx = np.flatnonzero(inside & (rng.random(n) < p))
    L = int(8 * decay_s * fs) + 2
    tt = np.arange(L) / fs
    for i in idx:
        pk = rng.uniform(*peak_g)
        gains = rng.uniform(0.3, 1.0, n_channels) * rng.choice([-1.0, 1.0], n_channels)
        ring = np.exp(-tt / decay_s) * np.sin(2 * np.pi * ring_hz * tt + rng.uniform(0, 2 * np.pi))
        j = min(L, n - i)
        out[i:i + j] += pk * np.outer(ring[:j], gains)
    return out


def icp(acc: np.ndarray, fs: float, rng: np.random.Generator, *, noise_g: float = 1e-3, hp_hz: float = 0.33,
        hp_order: int = 1, range_g: float = 50.0, shocks: np.ndarray | None = None,
        sign: np.ndarray | None = None) -> np.ndarray:
    """ICP channels in g from accelerations (n, k) in m/s².

    ``shocks``: extra impulsive content in g (from :func:`shock_events`) added before the
    amplifier saturates; ``sign``: per-channel mounting sign (−1 for the −x horizontals).
    """
    x = acc / G
    if shocks is not None:
        x = x + shocks
    x = highpass(x, fs, hp_hz, hp_order)
    x = x + noise_g * rng.standard_normal(x.shape)
    x = np.clip(x, -range_g, range_g)
    if sign is not None:
        x = x * np.asarray(sign)[None, :]
    return x


def dysinet(acc: np.ndarray, fs: float, rng: np.random.Generator, *, noise_g: float = 0.05, offset_g: float = 0.02,
            gain_error: float = 0.01, bandwidth_hz: float = 400.0, range_g: float = 50.0) -> tuple[np.ndarray, dict]:
    """Dysinet channels in g: DC-coupled, residual calibration offset and gain error per axis.

    Returns the signals and the calibration actually applied (``offset_g``, ``gain``), per channel.
    """
    k = acc.shape[1]
    off = rng.uniform(-offset_g, offset_g, k)
    gain = 1.0 + rng.uniform(-gain_error, gain_error, k)
    x = lowpass(acc / G, fs, bandwidth_hz, 2) * gain[None, :] + off[None, :]
    x = x + noise_g * rng.standard_normal(x.shape)
    return np.clip(x, -range_g, range_g), {"offset_g": off.tolist(), "gain": gain.tolist()}


def ifm_signal(acc: np.ndarray, fs: float, *, hp_hz: float = 1.0) -> np.ndarray:
    """VSA004 response (noise-free, in g) on the twin's grid; noise is added at the module's clock."""
    return highpass(acc / G, fs, hp_hz, 1)


def upsample(x: np.ndarray, fs_in: float, fs_out: float, n_out: int) -> np.ndarray:
    """Cubic (Catmull-Rom) interpolation of ``x`` (n, k) at ``fs_in`` onto ``k / fs_out``, k < n_out."""
    pos = np.arange(n_out) * (fs_in / fs_out)
    i = np.clip(np.floor(pos).astype(np.int64), 1, x.shape[0] - 3)
    f = (pos - i)[:, None]
    p0, p1, p2, p3 = x[i - 1], x[i], x[i + 1], x[i + 2]
    return p1 + 0.5 * f * (p2 - p0 + f * (2 * p0 - 5 * p1 + 4 * p2 - p3 + f * (3 * (p1 - p2) + p3 - p0)))


def pulse_train(t: np.ndarray, edges: np.ndarray, *, duty: float = 0.1, high_v: float = 2.5) -> np.ndarray:
    """IGW200 output sampled at ``t``: high for ``duty`` of a revolution before each falling edge."""
    from pipeline.io.ifm import pulse_wave

    return pulse_wave(t, edges, duty=duty, high=high_v)
