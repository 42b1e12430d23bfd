"""Is a measurement a running screen in the units it claims?  Checked before a model reads it.

A unit slip does not make a test unreadable: accelerations written in g or mm/s², or a file
stamped with the wrong sampling rate, give features a model scores with confidence (a test
in mm/s² reads as a confident fault).  Two facts of a running screen catch them:

- **its g-force** (Section 2.2: ``A omega^2`` with ``A`` half the stroke): screens are built
  for 3-7 g and at most 15 g (the test screen: +-4.4 g at 90 % weight, Section 3.1); under 1 g
  it throws no material, so a steady acceleration outside ``g_range`` is a unit error;
- **its steady vibration runs at the shaft speed**: the unbalanced motors force it there, so
  the dominant steady frequency (scipy's Welch PSD) must match the speed channel's
  ``rpm / 60``; a wrong sampling rate scales one and not the other.

Only channels no quality flag marks (saturated, masked, non-finite) are read.  No library
does this check; the arithmetic is the thesis's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal

from pipeline.io.measurement import Measurement
from pipeline.io.phases import segment_phases
from pipeline.names import CORNERS, RPM_CHANNELS

G0 = 9.80665  #: m/s² per g


@dataclass(frozen=True)
class SteadyCheck:
    """Bounds a running screen's steady phase keeps.

    Parameters
    ----------
    g_range : (float, float)
        Steady acceleration amplitude along the stroke, in g.
    speed_tol : float
        Largest relative gap between the dominant steady frequency and ``rpm / 60``.
    min_rpm, steady_tol : float
        How the steady phase is cut (as the feature recipe cuts it).
    """

    g_range: tuple[float, float] = (1.0, 20.0)
    speed_tol: float = 0.1
    min_rpm: float = 200.0
    steady_tol: float = 0.03


def steady_motion(m: Measurement, check: SteadyCheck = SteadyCheck()) -> dict[str, float] | None:
    """The steady phase's operating speed (rpm), dominant frequency (Hz) and g-force (g).

    The g-force is the median over the unflagged corners of ``sqrt(2) * RMS`` of the
    acceleration magnitude ``hypot(a_x, a_z)`` (m/s²) divided by ``G0``: the amplitude along a
    linear stroke.  The frequency is the peak of the mean Welch PSD of those channels.

    Returns
    -------
    dict or None
        ``rpm``, ``freq_hz``, ``g``; None without a speed channel, a steady phase or an
        unflagged corner.
    """
    rpm_cols = [c for c in RPM_CHANNELS if c in m.data]
    if not rpm_cols:
        return None
    r = m.data[rpm_cols].to_numpy(dtype=float)
    n = np.isfinite(r).sum(axis=1)
    # both tachos where both read, the one that does where one drops out (as the feature recipe)
    rpm = np.where(n > 0, np.nansum(r, axis=1) / np.maximum(n, 1), np.nan)
    spans = segment_phases(rpm, min_rpm=check.min_rpm, steady_tol=check.steady_tol)
    if spans.steady is None:
        return None
    i0, i1 = spans.steady
    flagged = {c for kind in ("saturated", "masked") for c, s in m.quality.get(kind, {}).items() if s}
    amps, segs = [], []
    for corner in CORNERS:
        chans = [f"{corner}_x", f"{corner}_z"]
        if any(c not in m.data or c in flagged for c in chans):
            continue
        xz = m.data[chans].to_numpy(dtype=float)[i0:i1]
        if len(xz) < 8 or not np.all(np.isfinite(xz)):
            continue
        xz = xz - xz.mean(axis=0)
        amps.append(np.sqrt(2.0 * np.mean(np.sum(xz ** 2, axis=1))))
        segs.append(xz)
    if not amps:
        return None
    seg = np.concatenate(segs, axis=1)
    f, P = scipy.signal.welch(seg, fs=m.fs, nperseg=min(len(seg), int(4 * m.fs)), axis=0)
    return {"rpm": spans.rpm_op, "freq_hz": float(f[np.argmax(P.mean(axis=1))]), "g": float(np.median(amps) / G0)}


def implausible(m: Measurement, check: SteadyCheck = SteadyCheck()) -> str | None:
    """Why the measurement cannot be a running screen in m/s² at its stated rate, or None."""
    s = steady_motion(m, check)
    if s is None:
        return None
    lo, hi = check.g_range
    if not lo <= s["g"] <= hi:
        hint = "in g, not m/s²" if s["g"] < lo else "in mm/s², not m/s²"
        return (f"steady acceleration {s['g']:.3g} g at {s['rpm']:.0f} rpm is outside the {lo:g}-{hi:g} g a running "
                f"screen makes: are the accelerations {hint}?")
    shaft = s["rpm"] / 60.0
    if abs(s["freq_hz"] - shaft) > check.speed_tol * shaft:
        return (f"steady vibration at {s['freq_hz']:.2f} Hz but the speed channel says {s['rpm']:.0f} rpm "
                f"({shaft:.2f} Hz): the sampling rate ({m.fs:g} Hz) or the speed channel is wrong")
    return None
