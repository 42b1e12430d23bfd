"""A cheap synthetic start-run-stop test with known modes, for tests and the benchmark.

Not the screen model (that is :mod:`pipeline.dynamics`): a few modal oscillators driven
by a rotating unbalance whose phase is the integral of ω(t), so that transient PSDs show
peaks at the chosen modal frequencies and the steady phase traces an ellipse.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import signal

from pipeline.io.measurement import Measurement
from pipeline.names import SENSOR_CHANNELS

#: Default modes: frequency (Hz), damping ratio, shape over the 8 channels.
DEFAULT_MODES: tuple[tuple[float, float, tuple[float, ...]], ...] = (
    (5.5, 0.05, (1.0, 0.3, 1.0, 0.3, 1.0, 0.3, 1.0, 0.3)),  # bounce-like
    (8.5, 0.05, (-1.0, 0.2, -0.8, 0.2, 1.0, 0.2, 0.8, 0.2)),  # pitch-like
    (11.5, 0.05, (-0.6, 0.8, 0.6, -0.8, -0.6, 0.8, 0.6, -0.8)),  # roll/yaw-like
)


def rpm_envelope(
    fs: float = 1200.0,
    duration: float = 110.0,
    rpm_op: float = 990.0,
    t_on: float = 1.0,
    t_ramp: float = 5.0,
    t_off: float | None = None,
    t_coast: float = 12.0,
) -> np.ndarray:
    """Speed (rpm) per sample: off, linear start, steady, linear coast-down, off.

    The coast-down starts at ``t_off`` s (default: 15 s before the end).
    """
    if t_off is None:
        t_off = duration - 15.0
    t = np.arange(int(round(duration * fs))) / fs
    up = np.clip((t - t_on) / t_ramp, 0.0, 1.0)
    down = np.clip(1.0 - (t - t_off) / t_coast, 0.0, 1.0)
    return rpm_op * np.minimum(up, down)


def modal_response(
    rpm: np.ndarray,
    fs: float,
    modes=DEFAULT_MODES,
    *,
    unbalance: float = 0.1,
    ratio_xz: float = 0.6,
    angle_deg: float = 45.0,
) -> np.ndarray:
    """Acceleration (m/s²) of 8 channels, shape (n, 8), from modal superposition.

    The unbalance force ``∝ ω²`` acts along a line at ``angle_deg`` plus a weaker
    perpendicular component (``ratio_xz``), so the steady orbit is an ellipse.
    """
    w = 2.0 * np.pi * np.asarray(rpm, float) / 60.0
    phi = np.cumsum(w) / fs
    th = np.radians(angle_deg)
    F = unbalance * w**2 * np.cos(phi)
    G = unbalance * ratio_xz * w**2 * np.sin(phi)
    force_z = F * np.sin(th) + G * np.cos(th)
    force_x = F * np.cos(th) - G * np.sin(th)
    out = np.zeros((w.size, len(SENSOR_CHANNELS)))
    # Rigid (mass-line) part: a = F / m.
    out[:, 0::2] += force_z[:, None] * 1e-2
    out[:, 1::2] += force_x[:, None] * 1e-2
    for fn, zeta, shape in modes:
        wn = 2 * np.pi * fn
        # Modal acceleration per unit force, s² / (s² + 2ζωs + ω²), by the bilinear map.
        b, a = signal.bilinear([1.0, 0.0, 0.0], [1.0, 2 * zeta * wn, wn * wn], fs)
        q = signal.lfilter(b, a, force_z + 0.3 * force_x) * 2e-2
        out += q[:, None] * np.asarray(shape)[None, :]
    return out


def synthetic_test(
    duration: float = 110.0,
    fs: float = 1200.0,
    *,
    modes=DEFAULT_MODES,
    noise: float = 0.02,
    seed: int = 0,
    meta: dict | None = None,
) -> Measurement:
    """A canonical measurement: 8 channels (m/s²), ``rpm_L``/``rpm_R`` (rpm)."""
    rng = np.random.default_rng(seed)
    rpm = rpm_envelope(fs, duration)
    acc = modal_response(rpm, fs, modes)
    acc += noise * rng.standard_normal(acc.shape)
    data = pd.DataFrame(acc, columns=list(SENSOR_CHANNELS))
    data["rpm_L"] = rpm
    data["rpm_R"] = rpm * (1.0 + 1e-3 * rng.standard_normal(rpm.size))
    base = {"source": "simulated", "fault_corner": "none", "id": f"synthetic-{seed}"}
    return Measurement(data=data, fs=fs, meta={**base, **(meta or {})})
