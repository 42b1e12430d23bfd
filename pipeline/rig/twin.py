"""The 6-DOF rigid-body twin of the virtual rig: richer than the 4-DOF training model on purpose.

State ``q = (x, y, z, pitch, roll, yaw)`` of the CG from the *unloaded* position (as the
4-DOF engines), small-angle kinematics: a body point ``r`` moves by
``u = (x, y, z) + (roll, pitch, yaw) x r``.  Added over the 4-DOF model (the role ADAMS
played in thesis 2.3.4): lateral bounce and yaw with a lateral stiffness per isolator
type, nonlinear isolator laws (:mod:`pipeline.rig.isolators`), the full unbalance force
of each weight including the tangential term ``S Phi''`` (which is what excites the
screen while the weights see-saw), and lateral forcing of unsynchronised motors.

The integrator is the fixed-step classical RK4 of :func:`pipeline.dynamics.simulate_rk4`,
vectorised over a batch of tests (one ``matmul`` maps all corners of all tests), with
the generalised forcing evaluated chunk by chunk so memory stays bounded.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
import scipy.optimize

from pipeline.dynamics.engines import rk4_step
from pipeline.dynamics.kinematics import corner_positions
from pipeline.dynamics.modal import Mode
from pipeline.dynamics.params import ScreenParams
from pipeline.dynamics.rigid6 import DOF4_IN_6, DOFS6, modal_analysis6, point_jacobian6  # noqa: F401  (re-exported)
from pipeline.rig.isolators import (IsolatorLaw, LawArrays, contact, static_compression, vertical_force,
                                    vertical_tangent)

@dataclass(frozen=True)
class TwinParams:
    """One test's twin: rigid body, corner laws and yaw inertia.

    Attributes
    ----------
    screen : ScreenParams
        Mass, pitch/roll inertia and geometry (its ``isolators`` are not used).
    laws : tuple of IsolatorLaw, length 4
        Corner force laws in ``CORNERS`` order.
    Jz : float
        Yaw inertia, kg m² (not in Table 21; estimated from the box dimensions).
    """

    screen: ScreenParams
    laws: tuple[IsolatorLaw, ...]
    Jz: float = 1960.0

    @property
    def corners(self) -> np.ndarray:
        return corner_positions(self.screen)

    @property
    def mass_vector(self) -> np.ndarray:
        p = self.screen
        return np.array([p.mass, p.mass, p.mass, p.Jy, p.Jx, self.Jz])

    def corner_jacobian(self) -> np.ndarray:
        """(6, 12): ``u = q @ J`` gives corner displacements ordered (x of 4, y of 4, z of 4)."""
        Js = [point_jacobian6(r) for r in self.corners]
        return np.concatenate([np.stack([J[d] for J in Js], axis=1) for d in range(3)], axis=1)

    def sensor_jacobian(self) -> np.ndarray:
        """(8, 6): corner (z, x) motions in ``SENSOR_CHANNELS`` order."""
        rows = []
        for r in self.corners:
            J = point_jacobian6(r)
            rows += [J[2], J[0]]
        return np.array(rows)


class Forcing:
    """Generalised excitation of a batch: ``__call__(t) -> (B, len(t), 6)``."""

    def __call__(self, t: np.ndarray) -> np.ndarray:  # pragma: no cover - interface
        raise NotImplementedError


@dataclass
class MotorForcing(Forcing):
    """Two side motors per test; speeds from a callable per test ``speeds(t) -> (phase, omega, alpha)``, each (2, T).

    Parameters
    ----------
    S : array (B,)
        Static moment ``weight_setting * WM / 2``, kg m.
    positions : array (B, 2, 3)
        Motor positions relative to the CG, m (left, right).
    alpha_deg, offset_deg : float
        Drive angle and out-of-plane tilt.
    tangential : bool
        Include the ``S Phi''`` term of each weight (off: the 4-DOF model's force).
    lateral : bool
        Include the lateral ``+-S w^2 cos(Phi)`` components (they cancel for synchronised motors).
    """

    speeds: Sequence[Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]]
    S: np.ndarray
    positions: np.ndarray
    alpha_deg: float = 50.0
    offset_deg: float = 0.0
    tangential: bool = True
    lateral: bool = True

    def __post_init__(self):
        a, o = np.deg2rad(self.alpha_deg), np.deg2rad(self.offset_deg)
        ud = np.array([np.cos(a) * np.cos(o), np.sin(o), np.sin(a) * np.cos(o)])
        uy = np.array([0.0, 1.0, 0.0])
        B = len(self.speeds)
        # generalised-force basis per test and motor: (B, 2, 6) for the drive and the lateral direction
        self._gd = np.stack([[point_jacobian6(self.positions[b, j]).T @ ud for j in range(2)] for b in range(B)])
        self._gy = np.stack([[point_jacobian6(self.positions[b, j]).T @ uy for j in range(2)] for b in range(B)])

    def __call__(self, t: np.ndarray) -> np.ndarray:
        out = np.empty((len(self.speeds), t.size, 6))
        sign = (1.0, -1.0)
        for b, sp in enumerate(self.speeds):
            ph, w, al = sp(t)
            acc = np.zeros((t.size, 6))
            for j in range(2):
                s, c = np.sin(ph[j]), np.cos(ph[j])
                w2 = w[j] * w[j]
                drive = w2 * s - (al[j] * c if self.tangential else 0.0)
                acc += np.outer(drive, self._gd[b, j])
                if self.lateral:
                    lat = w2 * c + (al[j] * s if self.tangential else 0.0)
                    acc += np.outer(sign[j] * lat, self._gy[b, j])
            out[b] = self.S[b] * acc
        return out


@dataclass
class ImpulseForcing(Forcing):
    """Modal-hammer impacts: half-sine pulses at a body point (thesis 3.6, Appendix E).

    ``times[b]``, ``peaks[b]``: impact times (s) and peak forces (N) of test ``b``;
    ``point`` the impact position relative to the CG, ``direction`` the unit force vector.
    """

    times: Sequence[np.ndarray]
    peaks: Sequence[np.ndarray]
    point: np.ndarray
    direction: np.ndarray
    contact_s: float = 0.005

    def __post_init__(self):
        d = np.asarray(self.direction, float)
        self._g = point_jacobian6(np.asarray(self.point, float)).T @ (d / np.linalg.norm(d))

    def magnitude(self, b: int, t: np.ndarray) -> np.ndarray:
        f = np.zeros(t.size)
        for t0, pk in zip(self.times[b], self.peaks[b]):
            s = (t - t0) / self.contact_s
            on = (s > 0) & (s < 1)
            f[on] += pk * np.sin(np.pi * s[on])
        return f

    def __call__(self, t: np.ndarray) -> np.ndarray:
        return np.stack([np.outer(self.magnitude(b, t), self._g) for b in range(len(self.times))])


@dataclass
class TwinResult:
    """Twin output on ``t = k / fs`` (float32 to keep a campaign in memory).

    ``q``: (B, n, 6) displacement from the unloaded position; ``qdd``: (B, n, 6).
    ``q_static``: (B, 6) the static equilibrium the run started from.
    """

    t: np.ndarray
    q: np.ndarray
    qdd: np.ndarray
    q_static: np.ndarray
    params: list[TwinParams] = field(default_factory=list)

    def sensor_acc(self, b: int) -> np.ndarray:
        """Corner accelerations of test ``b``, m/s², (n, 8) in ``SENSOR_CHANNELS`` order."""
        return self.qdd[b].astype(np.float64) @ self.params[b].sensor_jacobian().T

    def corner_compression(self, b: int) -> np.ndarray:
        """Compression of the four isolators of test ``b``, m, (n, 4)."""
        J = self.params[b].corner_jacobian()
        return -(self.q[b].astype(np.float64) @ J[:, 8:12])


class _Batch:
    def __init__(self, params: Sequence[TwinParams]):
        self.B = len(params)
        self.J = np.stack([p.corner_jacobian() for p in params])            # (B, 6, 12)
        self.JT = np.ascontiguousarray(np.transpose(self.J, (0, 2, 1)))     # (B, 12, 6)
        self.minv = np.stack([1.0 / p.mass_vector for p in params])          # (B, 6)
        self.grav = np.zeros((self.B, 6))
        self.grav[:, 2] = [-p.screen.mass * p.screen.g for p in params]
        self.laws = LawArrays.stack([list(p.laws) for p in params])
        self.zeta = np.array([p.screen.zeta for p in params])[:, None]
        for k in ("cz", "cx", "cy"):
            setattr(self.laws, k, getattr(self.laws, k) * self.zeta)
        # one geometry for the whole batch (the usual case): plain 2-D products
        self.shared = bool(np.all(self.J == self.J[:1]))
        self.J0, self.J0T = self.J[0], np.ascontiguousarray(self.J[0].T)
        self._F = np.empty((self.B, 12))

    def restoring(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Generalised isolator force, (B, 6)."""
        if self.shared:
            u, v = q @ self.J0, qd @ self.J0
        else:
            uv = np.matmul(np.stack([q, qd], axis=1), self.J)                # (B, 2, 12)
            u, v = uv[:, 0], uv[:, 1]
        fx, fy, fz = self.laws.forces(-u[:, 8:], -v[:, 8:], u[:, :4], u[:, 4:8], v[:, :4], v[:, 4:8])
        F = self._F
        F[:, :4], F[:, 4:8], F[:, 8:] = fx, fy, fz
        if self.shared:
            return F @ self.J0T
        return np.matmul(F[:, None, :], self.JT)[:, 0]


def static_equilibrium(p: TwinParams) -> np.ndarray:
    """Static equilibrium of one twin under gravity, q (6,) from the unloaded position."""
    b = _Batch([p])
    sp = p.screen
    # first guess: per-corner loads of a statically determinate split, then the laws' compressions
    r = p.corners
    share_f2 = sp.b / (sp.a + sp.b)
    loads = np.array([(share_f2 if r_[0] > 0 else 1 - share_f2) * sp.mass * sp.g / 2 for r_ in r])
    d = np.array([static_compression(l, f) for l, f in zip(p.laws, loads)])
    Jz = p.corner_jacobian()[:, 8:12].T                                      # (4, 6) z rows
    guess, *_ = np.linalg.lstsq(Jz, -d, rcond=None)

    def residual(q):
        return (b.restoring(q[None], np.zeros((1, 6))) + b.grav)[0] * b.minv[0]

    flat = np.array([0.0, 0.0, -float(d.mean()), 0.0, 0.0, 0.0])
    best = None
    for start in (guess, flat, 0.5 * (guess + flat)):
        for method in ("hybr", "lm"):
            sol = scipy.optimize.root(residual, start, method=method)
            if best is None or np.abs(residual(sol.x)).max() < np.abs(residual(best.x)).max():
                best = sol
            if np.abs(residual(best.x)).max() < 1e-9:
                return best.x
    sol = best
    if np.abs(residual(sol.x)).max() > 1e-6:
        raise RuntimeError(f"twin static equilibrium did not converge ({sol.message}); laws: {[l.name for l in p.laws]}")
    return sol.x


def linear_modes(p: TwinParams) -> list[Mode]:
    """Modes of the twin linearised about its static equilibrium (tangent stiffness of each
    law at its compression, shear times contact): what a hammer test of the rig sees."""
    q = static_equilibrium(p)
    d = -(q @ p.corner_jacobian()[:, 8:12])                                # compression per corner
    on = np.array([float(contact(l, np.array(di))) for l, di in zip(p.laws, d)])
    kz = np.array([float(vertical_tangent(l, np.array(di))) for l, di in zip(p.laws, d)])
    L = p.laws
    k = (on * [l.kx for l in L], on * [l.ky for l in L], kz)
    c = (on * [l.cx for l in L], on * [l.cy for l in L], np.array([l.cz for l in L]))
    sp = p.screen
    return modal_analysis6(sp.mass, sp.Jy, sp.Jx, p.Jz, p.corners, k, c)


def simulate_twin(params: Sequence[TwinParams], forcing: Forcing, duration: float, *, h: float = 1.0 / 2400.0,
                  fs: float = 2400.0, chunk_s: float = 2.0, q0: np.ndarray | None = None) -> TwinResult:
    """Integrate a batch of twins under ``forcing`` with fixed-step RK4.

    Parameters
    ----------
    params : sequence of TwinParams, length B
    forcing : Forcing
        Generalised excitation of all B tests.
    duration : float
        s.
    h : float
        RK4 step, s; ``fs`` must be ``1 / (n h)``.
    q0 : (B, 6), optional
        Initial displacement; default: each test's static equilibrium, at rest.
    """
    n_sub = int(round(1.0 / (fs * h)))
    if n_sub < 1 or abs(1.0 / (fs * h) - n_sub) > 1e-6:
        raise ValueError(f"output rate {fs} Hz is not an integer fraction of 1/h = {1 / h:g} Hz")
    b = _Batch(params)
    B = b.B
    n_out = int(round(duration * fs)) + 1
    n_steps = (n_out - 1) * n_sub
    q_st = np.stack([static_equilibrium(p) for p in params])
    q = q_st.copy() if q0 is None else np.array(q0, float).reshape(B, 6)
    qd = np.zeros((B, 6))
    Q_out = np.empty((B, n_out, 6), dtype=np.float32)
    A_out = np.empty((B, n_out, 6), dtype=np.float32)
    minv, grav = b.minv, b.grav

    def accel(q, qd, u):
        return (b.restoring(q, qd) + grav + u) * minv

    chunk = max(int(chunk_s / h), 1)
    k = 0
    while k <= n_steps:
        k_end = min(k + chunk, n_steps)
        t_half = (k + np.arange(2 * (k_end - k) + 1) * 0.5) * h
        U = forcing(t_half)                                                   # (B, 2m+1, 6)
        for i in range(k_end - k + (1 if k_end == n_steps else 0)):
            kk = k + i
            u0 = U[:, 2 * i]
            a0 = accel(q, qd, u0)
            if kk % n_sub == 0:
                j = kk // n_sub
                Q_out[:, j], A_out[:, j] = q, a0
            if kk == n_steps:
                break
            q, qd = rk4_step(accel, q, qd, a0, U[:, 2 * i + 1], U[:, 2 * i + 2], h)
        if k_end == n_steps:
            break
        k = k_end
    t = np.arange(n_out) / fs
    return TwinResult(t=t, q=Q_out, qdd=A_out, q_static=q_st, params=list(params))


def static_loads(p: TwinParams, q: np.ndarray) -> np.ndarray:
    """Vertical isolator force per corner at displacement ``q`` (6,), N (4,)."""
    d = -(q @ p.corner_jacobian()[:, 8:12])
    return np.array([float(vertical_force(l, np.array(di))) for l, di in zip(p.laws, d)])
