"""Exciter force models (thesis 2.3.2, Appendix F) as generalised forces on ``q``.

Each model turns the shaft speeds and angles of its drives into force vectors at the
exciter positions; :func:`pipeline.dynamics.kinematics.generalized_force` maps them onto
``(x, z, theta, phi)`` (or the 6-DOF body's coordinates) by virtual work, so the pitch and roll moments of Eq. 29, 44 and
47 follow from the geometry instead of being typed in.

Force amplitude: the catalogue's 45.78 kN at 960 rpm for a working moment of 906 kg·cm
(Appendix A) is ``WM/2 * omega^2``: the working moment is twice the static moment
``m r`` (Section 1.2.1.1.3).  Eq. 28 uses ``WM/2``; the motor models of Appendix F
(Eq. 43, 46) print ``WM`` and would double the force; we use ``WM/2`` throughout.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pipeline.dynamics.envelope import Envelope
from pipeline.dynamics.kinematics import generalized_force


def _drive_dir(alpha: float, offset: float) -> np.ndarray:
    """Unit vector of the drive line at ``alpha`` to the horizontal, tilted ``offset`` out of plane."""
    return np.array([np.cos(alpha) * np.cos(offset), np.sin(offset), np.sin(alpha) * np.cos(offset)])


@dataclass(frozen=True)
class GearboxExciter:
    """Exciter gearboxes geared to one shaft speed (Eq. 28-29).

    Parameters
    ----------
    working_moment : float
        Working moment per gearbox (2 x static moment), kg·m.
    weight_setting : float
        Fraction of the full unbalance (0-1].
    alpha_deg : float
        Drive angle to the horizontal, degrees.
    e, f : float
        Height above and distance towards discharge from the CG of the exciters, m.
    g : tuple of float
        Lateral position of each gearbox, m (positive to the left); its length is the
        number of gearboxes.
    phase_deg : tuple of float
        Phase difference ``delta_i`` of each gearbox, degrees.
    offset_deg : float
        Out-of-plane tilt of the resultant, degrees: the imperfection that excites roll.
    """

    working_moment: float
    weight_setting: float = 1.0
    alpha_deg: float = 45.0
    e: float = 0.0
    f: float = 0.0
    g: tuple[float, ...] = (0.0,)
    phase_deg: tuple[float, ...] = ()
    offset_deg: float = 0.0
    kind: str = "gearbox"

    n_drives = 1

    def validate(self) -> "GearboxExciter":
        _check_common(self)
        if self.phase_deg and len(self.phase_deg) != len(self.g):
            raise ValueError(f"gearbox exciter: {len(self.g)} positions g but {len(self.phase_deg)} phase_deg")
        return self

    def generalized_force(self, omega: np.ndarray, phase: np.ndarray, dofs: int = 4) -> np.ndarray:
        """``omega``, ``phase``: shape (1, T) in rad/s and rad. Returns (T, dofs)."""
        S = self.weight_setting * self.working_moment / 2.0
        u = _drive_dir(np.deg2rad(self.alpha_deg), np.deg2rad(self.offset_deg))
        deltas = np.deg2rad(self.phase_deg) if self.phase_deg else np.zeros(len(self.g))
        amp = S * omega[0] ** 2
        # A force of fixed direction: its generalised force is amplitude x constant vector.
        coef = [amp * np.sin(phase[0] + di) for di in deltas]
        basis = [generalized_force(np.array([self.f, gi, self.e]), u, dofs) for gi in self.g]
        return _assemble(coef, basis)


@dataclass(frozen=True)
class SideMotors:
    """Two counter-rotating unbalanced motors on the side plates (Appendix F, Eq. 43-44).

    Drive 0 is the left motor, drive 1 the right.  Their lateral components
    ``+-S omega^2 cos(Phi)`` cancel only while the motors run in phase.
    """

    working_moment: float
    weight_setting: float = 1.0
    alpha_deg: float = 50.0
    e: float = 0.0
    f: float = 0.0
    g: tuple[float, float] = (0.0, 0.0)
    offset_deg: float = 0.0
    kind: str = "side_motors"

    n_drives = 2

    def validate(self) -> "SideMotors":
        _check_common(self)
        if len(self.g) != 2:
            raise ValueError(f"side motors need 2 lateral positions g, got {self.g}")
        return self

    def generalized_force(self, omega: np.ndarray, phase: np.ndarray, dofs: int = 4) -> np.ndarray:
        S = self.weight_setting * self.working_moment / 2.0
        alpha = np.deg2rad(self.alpha_deg)
        coef, basis = [], []
        sc = _SinCos(omega, phase, S)
        for j, sign in enumerate((1.0, -1.0)):
            r = np.array([self.f, self.g[j], self.e])
            s, c = sc(j)
            coef += [s, sign * c]
            basis += [generalized_force(r, _drive_dir(alpha, np.deg2rad(self.offset_deg)), dofs),
                      generalized_force(r, np.array([0.0, 1.0, 0.0]), dofs)]
        return _assemble(coef, basis)


@dataclass(frozen=True)
class TopMotors:
    """Two unbalanced motors on top, on orthogonal base plates (Appendix F, Eq. 45-47).

    Drive 0 is the top motor at ``(f[0], e[0])``, drive 1 the bottom one.  The force
    components perpendicular to the drive line cancel only when the motors are in sync.
    """

    working_moment: float
    weight_setting: float = 1.0
    alpha_deg: float = 50.0
    e: tuple[float, float] = (0.0, 0.0)
    f: tuple[float, float] = (0.0, 0.0)
    offset_deg: float = 0.0
    kind: str = "top_motors"

    n_drives = 2

    def validate(self) -> "TopMotors":
        _check_common(self)
        if len(self.e) != 2 or len(self.f) != 2:
            raise ValueError(f"top motors need two e and two f, got e={self.e}, f={self.f}")
        return self

    def generalized_force(self, omega: np.ndarray, phase: np.ndarray, dofs: int = 4) -> np.ndarray:
        S = self.weight_setting * self.working_moment / 2.0
        alpha, off = np.deg2rad(self.alpha_deg), np.deg2rad(self.offset_deg)
        u_drive = _drive_dir(alpha, off)
        u_perp = np.array([-np.sin(alpha), 0.0, np.cos(alpha)])
        coef, basis = [], []
        sc = _SinCos(omega, phase, S)
        for j, sign in enumerate((1.0, -1.0)):
            r = np.array([self.f[j], 0.0, self.e[j]])
            s, c = sc(j)
            coef += [s, sign * c]
            basis += [generalized_force(r, u_drive, dofs), generalized_force(r, u_perp, dofs)]
        return _assemble(coef, basis)


class _SinCos:
    """``S omega_j^2 sin(Phi_j)`` and ``... cos(Phi_j)`` per drive, computed once for identical drives."""

    def __init__(self, omega: np.ndarray, phase: np.ndarray, S: float):
        self.omega, self.phase, self.S, self.cache = omega, phase, S, {}

    def __call__(self, j: int):
        for k, v in self.cache.items():
            if np.array_equal(self.omega[k], self.omega[j]) and np.array_equal(self.phase[k], self.phase[j]):
                return v
        amp = self.S * self.omega[j] ** 2
        self.cache[j] = (amp * np.sin(self.phase[j]), amp * np.cos(self.phase[j]))
        return self.cache[j]


def _assemble(coef: list[np.ndarray], basis: list[np.ndarray]) -> np.ndarray:
    """``sum_k coef_k(t) basis_k`` as (T, dofs): one (dofs x K) @ (K x T) product, time last for BLAS."""
    return (np.stack(basis, axis=1) @ np.stack(coef)).T


def _check_common(ex) -> None:
    if not np.isfinite(ex.working_moment) or ex.working_moment <= 0:
        raise ValueError(f"{ex.kind}: working_moment must be positive (kg·m), got {ex.working_moment!r}")
    if not (0.0 < ex.weight_setting <= 1.0):
        raise ValueError(f"{ex.kind}: weight_setting must lie in (0, 1], got {ex.weight_setting!r}")


EXCITERS = {"gearbox": GearboxExciter, "side_motors": SideMotors, "top_motors": TopMotors}


@dataclass(frozen=True)
class Drive:
    """One motor's deviation from the common envelope.

    Parameters
    ----------
    speed_factor : float
        Speed relative to the envelope.
    phase_deg : float
        Constant phase offset, degrees.
    desync_deg : float
        Phase offset at standstill, degrees, fading linearly to zero at ``desync_rpm``: two
        side motors only pull each other into step above a few hundred rpm (the
        vibration-induced synchronisation of the rig's drives, :mod:`pipeline.rig.drives`),
        so in the start-up and the run-down each weight has its own phase.
    desync_rpm : float
        Speed above which the motor is locked in step, rpm.  0: never locked, so a
        ``speed_factor`` off 1 lets the phase slip at every speed (the motors drift through
        every relative phase in a minute's run).  > 0: the speed difference acts with the
        same fade as ``desync_deg``, so at speed only ``phase_deg`` is left between the motors.
    """

    speed_factor: float = 1.0
    phase_deg: float = 0.0
    desync_deg: float = 0.0
    desync_rpm: float = 0.0


def _fade(d: Drive, omega: np.ndarray) -> np.ndarray:
    """1 at standstill, 0 from ``d.desync_rpm`` up, linear in the envelope speed ``omega`` (rad/s)."""
    return np.clip(1.0 - omega / (d.desync_rpm * 2.0 * np.pi / 60.0), 0.0, 1.0)


@dataclass(frozen=True)
class Excitation:
    """An exciter driven through an envelope: the time-dependent generalised force.

    Parameters
    ----------
    exciter : GearboxExciter | SideMotors | TopMotors
    envelope : Envelope
    drives : tuple of Drive
        One per motor (``exciter.n_drives``); default: all in sync at the envelope speed.
    dofs : {4, 6}
        Generalised coordinates the force is mapped onto (:func:`generalized_force`): the
        4-DOF model's, or the 6-DOF rigid body's, where the side motors' lateral force
        components drive lateral bounce and yaw too.
    """

    exciter: object
    envelope: Envelope
    drives: tuple[Drive, ...] = field(default=())
    dofs: int = 4

    def _drives(self) -> tuple[Drive, ...]:
        n = self.exciter.n_drives
        d = self.drives or (Drive(),) * n
        if len(d) != n:
            raise ValueError(f"{self.exciter.kind} has {n} drive(s), got {len(d)} Drive entries")
        return d

    def validate(self) -> "Excitation":
        if self.dofs not in (4, 6):
            raise ValueError(f"excitation dofs must be 4 or 6, got {self.dofs!r}")
        self.exciter.validate()
        self.envelope.validate()
        for d in self._drives():
            if not (0.5 < d.speed_factor < 1.5):
                raise ValueError(f"drive speed_factor {d.speed_factor} outside (0.5, 1.5)")
        return self

    def speeds(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Angular speed (rad/s) and shaft angle (rad) per drive, each shape (n_drives, T)."""
        w = self.envelope.omega(t)
        ph = self.envelope.phase(t)
        drives = self._drives()
        omegas, phases = [], []
        for d in drives:
            if d.desync_rpm > 0.0:
                fade = _fade(d, w)
                omegas.append(w * (1.0 + (d.speed_factor - 1.0) * fade))
                phases.append(ph + (d.speed_factor - 1.0) * self._slip(t, d) + np.deg2rad(d.phase_deg)
                              + np.deg2rad(d.desync_deg) * fade)
            else:
                omegas.append(w * d.speed_factor)
                phases.append(ph * d.speed_factor + np.deg2rad(d.phase_deg))
        # the fading offset's own rate (degrees over a ramp of seconds) is left out of omega: the force
        # amplitude goes with omega^2 and the offset moves the phase, not the speed, to first order
        return np.stack(omegas), np.stack(phases)

    def _slip(self, t: np.ndarray, d: Drive) -> np.ndarray:
        """``int_0^t omega fade ds`` (rad): the phase a unit speed difference builds up out of step."""
        env = self.envelope
        tg = np.linspace(0.0, max(env.duration, float(np.max(t, initial=0.0))), 20001)
        wg = env.omega(tg)
        g = wg * _fade(d, wg)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (g[1:] + g[:-1]) * np.diff(tg))])
        return np.interp(t, tg, cum)

    def force(self, t: np.ndarray) -> np.ndarray:
        """Generalised excitation force at times ``t`` (s), shape (T, dofs)."""
        omega, phase = self.speeds(np.asarray(t, dtype=float))
        return self.exciter.generalized_force(omega, phase, self.dofs)

    def rpm(self, t: np.ndarray) -> np.ndarray:
        """Speed of each drive, rpm, shape (n_drives, T)."""
        omega, _ = self.speeds(np.asarray(t, dtype=float))
        return omega * 60.0 / (2.0 * np.pi)
