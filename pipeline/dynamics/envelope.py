"""Speed envelopes: stationary, ramp-up, steady, coast-down, stationary (thesis 2.4, 3.8.1).

The forcing phase of an exciter is the integral of its angular speed,
``Phi(t) = int_0^t omega(s) ds``, not ``omega(t) * t``.  The two agree only at constant
speed; during a ramp ``omega(t) * t`` would sweep the phase twice as fast as the shaft
turns and put the start-up resonance crossings at the wrong times.  Both ``omega`` and
``Phi`` are evaluated in closed form, so any engine can ask for them at any instant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

RPM_TO_RAD = 2.0 * np.pi / 60.0


@dataclass(frozen=True)
class Envelope:
    """Operating envelope of one run.

    Parameters
    ----------
    rpm_op : float
        Operating speed, rpm.
    t_stat : float
        Stationary time before the start and after the stop, s.
    t_up : float
        Ramp-up time, s (linear ramp).
    t_down : float
        Coast-down time, s.
    duration : float
        Total record length, s; the steady phase fills what the others leave.
    coastdown : {"linear", "exponential"}
        ``linear`` as the thesis's model; ``exponential`` as measured (Section 2.4.2):
        ``rpm = rpm_op exp(-s / tau)`` with ``tau`` chosen so that the speed reaches
        ``rpm_end`` after ``t_down``, then the weights stop.
    rpm_end : float
        Speed at the end of an exponential coast-down, rpm.
    """

    rpm_op: float = 960.0
    t_stat: float = 5.0
    t_up: float = 4.0
    t_down: float = 30.0
    duration: float = 110.0
    coastdown: str = "linear"
    rpm_end: float = 30.0

    def validate(self) -> "Envelope":
        if self.rpm_op <= 0 or not np.isfinite(self.rpm_op):
            raise ValueError(f"envelope rpm_op must be positive, got {self.rpm_op!r}")
        for name in ("t_stat", "t_up", "t_down", "duration"):
            v = getattr(self, name)
            if not np.isfinite(v) or v < 0:
                raise ValueError(f"envelope {name} must be >= 0 s, got {v!r}")
        if self.t_up <= 0 or self.t_down <= 0:
            raise ValueError("envelope t_up and t_down must be > 0 s")
        need = 2 * self.t_stat + self.t_up + self.t_down
        if need > self.duration + 1e-9:
            raise ValueError(
                f"envelope is longer than the run: 2*t_stat + t_up + t_down = {need:g} s "
                f"> duration = {self.duration:g} s")
        if self.coastdown not in ("linear", "exponential"):
            raise ValueError(f"envelope coastdown must be 'linear' or 'exponential', got {self.coastdown!r}")
        if self.coastdown == "exponential" and not (0 < self.rpm_end < self.rpm_op):
            raise ValueError(f"envelope rpm_end must lie in (0, rpm_op), got {self.rpm_end!r}")
        return self

    # phase boundaries, s
    @property
    def t_start(self) -> float:
        return self.t_stat

    @property
    def t_steady(self) -> float:
        return self.t_stat + self.t_up

    @property
    def t_coast(self) -> float:
        return self.duration - self.t_stat - self.t_down

    @property
    def t_rest(self) -> float:
        return self.duration - self.t_stat

    @property
    def tau(self) -> float:
        """Time constant of the exponential coast-down, s."""
        return self.t_down / np.log(self.rpm_op / self.rpm_end)

    def omega(self, t: np.ndarray) -> np.ndarray:
        """Angular speed, rad/s, at times ``t`` (s)."""
        t = np.asarray(t, dtype=float)
        w0 = self.rpm_op * RPM_TO_RAD
        out = np.zeros_like(t)
        up = (t >= self.t_start) & (t < self.t_steady)
        out[up] = w0 * (t[up] - self.t_start) / self.t_up
        out[(t >= self.t_steady) & (t < self.t_coast)] = w0
        dn = (t >= self.t_coast) & (t < self.t_rest)
        s = t[dn] - self.t_coast
        out[dn] = w0 * (1.0 - s / self.t_down) if self.coastdown == "linear" else w0 * np.exp(-s / self.tau)
        return out

    def phase(self, t: np.ndarray) -> np.ndarray:
        """Shaft angle ``int_0^t omega ds``, rad, at times ``t`` (s)."""
        t = np.asarray(t, dtype=float)
        w0 = self.rpm_op * RPM_TO_RAD
        s_up = np.clip(t - self.t_start, 0.0, self.t_up)
        phi = w0 * s_up**2 / (2.0 * self.t_up)
        phi = phi + w0 * np.clip(t - self.t_steady, 0.0, self.t_coast - self.t_steady)
        s = np.clip(t - self.t_coast, 0.0, self.t_down)
        if self.coastdown == "linear":
            phi = phi + w0 * (s - s**2 / (2.0 * self.t_down))
        else:
            phi = phi + w0 * self.tau * (1.0 - np.exp(-s / self.tau))
        return phi

    def rpm(self, t: np.ndarray) -> np.ndarray:
        """Speed in rpm at times ``t`` (s)."""
        return self.omega(t) / RPM_TO_RAD
