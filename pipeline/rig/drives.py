"""Motor speed and shaft angle of the two side motors over a rig test (thesis 2.4.2, 3.8.1).

Start: the VSD ramps both motors linearly to the operating speed (as the envelope of
:mod:`pipeline.dynamics.envelope`); below ``desync_rpm`` they are not yet synchronised
(each carries its own phase offset, fading out as the speed rises).

Stop: the motors are switched off and coast freely.  Each weight follows

    Phi'' = -Phi' / tau_j - w_p^2 cos(Phi) - mu sign(Phi') - kappa (w / w_op)^2 sin(Phi_j - Phi_k)

viscous bearing/windage loss (the exponential coast-down the thesis measured; ``tau``
longer when the motors are hot), gravity on the unbalance (bottom position at
``Phi = -pi/2``: the force points down the drive line), Coulomb friction, and the
vibration-induced synchronisation torque that keeps the two motors in step at speed and
lets go at low speed.  Once a weight can no longer pass over the top it swings back and
forth about the bottom: the thesis's 'see-saw' below ~200 rpm, which keeps exciting the
screen.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

RPM = 2.0 * np.pi / 60.0
BOTTOM = -0.5 * np.pi


@dataclass(frozen=True)
class DriveSpec:
    """Speed programme and motor dynamics of one test (both motors)."""

    rpm_op: float = 960.0
    t_pre: float = 3.0
    t_up: float = 4.0
    t_steady: float = 60.0
    t_down: float = 30.0            # s from switch-off until the speed reaches rpm_end (no gravity)
    rpm_end: float = 30.0
    tau_mismatch: float = 0.03      # relative difference of the two motors' time constants
    pendulum_hz: float = 1.0
    coulomb: float = 0.4            # rad/s^2
    sync_kappa: float = 20.0        # rad/s^2 at rpm_op
    desync_rpm: float = 250.0
    start_offsets: tuple[float, float] = (0.0, 0.0)   # rad, phase offsets at standstill
    phase0: float = BOTTOM

    @property
    def t_off(self) -> float:
        return self.t_pre + self.t_up + self.t_steady

    @property
    def tau(self) -> float:
        return self.t_down / np.log(self.rpm_op / self.rpm_end)


@dataclass
class DriveHistory:
    """Shaft angle, speed and angular acceleration of both motors on a uniform grid."""

    t: np.ndarray          # (n,)
    phase: np.ndarray      # (2, n) rad, left, right
    omega: np.ndarray      # (2, n) rad/s
    alpha: np.ndarray      # (2, n) rad/s^2
    t_rest: float          # when both weights have come to rest (s)

    @property
    def rpm(self) -> np.ndarray:
        return self.omega / RPM

    def bottom_crossings(self) -> list[np.ndarray]:
        """Times (s) at which each weight passes its bottom position: the pick-up's falling edges."""
        out = []
        for j in range(2):
            u = (self.phase[j] - BOTTOM) / (2 * np.pi)
            k = np.floor(u)
            idx = np.flatnonzero(k[1:] != k[:-1])
            # crossing of the integer level between idx and idx+1, by linear interpolation
            lev = np.maximum(k[idx], k[idx + 1])
            frac = (lev - u[idx]) / (u[idx + 1] - u[idx])
            out.append(self.t[idx] + frac * (self.t[idx + 1] - self.t[idx]))
        return out


def simulate_drives(specs: list[DriveSpec], duration: float, dt: float) -> list[DriveHistory]:
    """Shaft angles of both motors of every test, on ``t = k dt`` up to ``duration``.

    Vectorised over the batch; the free coast-down is integrated with RK4 at ``dt``.
    """
    B = len(specs)
    n = int(round(duration / dt)) + 1
    t = np.arange(n) * dt
    w0 = np.array([s.rpm_op * RPM for s in specs])[:, None]                  # (B, 1)
    t_pre = np.array([s.t_pre for s in specs])[:, None]
    t_up = np.array([s.t_up for s in specs])[:, None]
    phase = np.empty((B, 2, n))
    omega = np.empty((B, 2, n))
    # driven part: ramp and steady (closed form), with the start-up desynchronisation
    su = np.clip(t[None, :] - t_pre, 0.0, t_up)
    base_phase = w0 * su**2 / (2 * t_up) + w0 * np.clip(t[None, :] - t_pre - t_up, 0.0, None)
    base_omega = np.where(t[None, :] < t_pre, 0.0, np.where(t[None, :] < t_pre + t_up, w0 * su / t_up, w0))
    desync = np.array([s.desync_rpm * RPM for s in specs])[:, None]
    fade = np.clip(1.0 - base_omega / desync, 0.0, 1.0)
    dfade = np.where((base_omega < desync) & (t[None, :] >= t_pre) & (t[None, :] < t_pre + t_up), -w0 / t_up / desync, 0.0)
    offs = np.array([s.start_offsets for s in specs])                        # (B, 2)
    ph0 = np.array([s.phase0 for s in specs])[:, None, None]
    phase[:] = ph0 + base_phase[:, None, :] + offs[:, :, None] * fade[:, None, :]
    omega[:] = base_omega[:, None, :] + offs[:, :, None] * dfade[:, None, :]
    # free coast-down from each test's switch-off
    tau = np.array([[s.tau * (1 + 0.5 * s.tau_mismatch), s.tau * (1 - 0.5 * s.tau_mismatch)] for s in specs])
    wp2 = np.array([(2 * np.pi * s.pendulum_hz) ** 2 for s in specs])[:, None]
    mu = np.array([s.coulomb for s in specs])[:, None]
    kap = np.array([s.sync_kappa for s in specs])[:, None]
    i_off = np.array([int(np.ceil(s.t_off / dt)) for s in specs])
    k0 = int(i_off.min())
    p = np.stack([phase[b, :, i_off[b]] for b in range(B)])
    w = np.stack([omega[b, :, i_off[b]] for b in range(B)])
    sgn = np.array([1.0, -1.0])

    def acc(p, w):
        wm = 0.5 * (np.abs(w[:, 0]) + np.abs(w[:, 1]))[:, None]
        sync = kap * (wm / w0) ** 2 * np.sin(p[:, 0:1] - p[:, 1:2]) * sgn[None, :]
        return -w / tau - wp2 * np.cos(p) - mu * np.tanh(w / 0.05) - sync

    t_rest = np.full(B, duration)
    rest_found = np.zeros(B, dtype=bool)
    for k in range(k0, n):
        active = k >= i_off
        if k > k0:
            k1p, k1w = w, acc(p, w)
            k2p, k2w = w + 0.5 * dt * k1w, acc(p + 0.5 * dt * k1p, w + 0.5 * dt * k1w)
            k3p, k3w = w + 0.5 * dt * k2w, acc(p + 0.5 * dt * k2p, w + 0.5 * dt * k2w)
            k4p, k4w = w + dt * k3w, acc(p + dt * k3p, w + dt * k3w)
            pn = p + dt / 6 * (k1p + 2 * k2p + 2 * k3p + k4p)
            wn = w + dt / 6 * (k1w + 2 * k2w + 2 * k3w + k4w)
            adv = active & (k > i_off)
            p = np.where(adv[:, None], pn, p)
            w = np.where(adv[:, None], wn, w)
        phase[active, :, k] = p[active]
        omega[active, :, k] = w[active]
        if k % 240 == 0:
            still = active & (np.abs(w).max(axis=1) < 0.05) & (np.abs(np.cos(p)).max(axis=1) < 0.05)
            new = still & ~rest_found
            t_rest[new] = t[k]
            rest_found |= still
            if rest_found.all():
                phase[:, :, k + 1:] = p[:, :, None]
                omega[:, :, k + 1:] = 0.0
                break
    alpha = np.gradient(omega, dt, axis=2)
    return [DriveHistory(t=t, phase=phase[b], omega=omega[b], alpha=alpha[b], t_rest=float(t_rest[b])) for b in range(B)]
