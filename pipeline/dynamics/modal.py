"""Modal analysis of the linear screen model, and simulated hammer tests."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.dynamics.engines import Response, simulate_exact
from pipeline.dynamics.kinematics import corner_positions, generalized_force
from pipeline.dynamics.matrices import linear_model
from pipeline.dynamics.params import DOFS, ScreenParams
from pipeline.names import CORNERS


@dataclass(frozen=True)
class Mode:
    """One rigid-body mode.

    Attributes
    ----------
    dof : str
        Dominant DOF (``x``, ``z``, ``pitch`` or ``roll``; the 6-DOF twin's modes also
        ``y`` and ``yaw``): the one holding the largest
        share of the mode's kinetic energy ``M_ii |psi_i|^2``.  Energy, not raw shape
        amplitude, so metres and radians compare fairly.
    freq_hz : float
        Undamped natural frequency ``|lambda| / 2 pi``, Hz.
    damping_ratio : float
        ``-Re(lambda) / |lambda|``.
    shape : ndarray, shape (4,) or (6,)
        Real mode shape (displacement part), largest component +1.
    energy : dict
        Kinetic-energy fraction per DOF.
    """

    dof: str
    freq_hz: float
    damping_ratio: float
    shape: np.ndarray
    energy: dict

    def as_dict(self) -> dict:
        return {"dof": self.dof, "freq_hz": self.freq_hz, "damping_ratio": self.damping_ratio,
                "shape": [float(v) for v in self.shape],
                "energy": {k: float(v) for k, v in self.energy.items()}}


def modal_analysis(params: ScreenParams, dofs: int = 4) -> list[Mode]:
    """Natural frequencies, damping ratios and mode shapes, sorted by frequency.

    Complex eigenvalues of the first-order system, so non-proportional damping is handled;
    an overdamped (real) eigenvalue pair, which no screen has, is reported once with
    damping ratio 1.  ``dofs``: the linear model's, 4 (the thesis's) or 6 (lateral bounce and
    yaw too, as the simulator runs with ``sim.dofs=6``).
    """
    from pipeline.dynamics.rigid6 import DOFS6   # rigid6 builds on this module's Mode

    model = linear_model(params, dofs)
    names = DOFS6 if dofs == 6 else DOFS
    lam, V = np.linalg.eig(model.state_matrix)
    Mdiag = np.diag(model.M)
    modes: list[Mode] = []
    seen_real = False
    for i in np.argsort(np.abs(lam)):
        li = lam[i]
        if li.imag < 0 or (abs(li.imag) < 1e-12 and seen_real):
            continue
        seen_real = seen_real or abs(li.imag) < 1e-12
        modes.append(mode_from_eigenpair(li, V[:dofs, i], Mdiag, names))
    return sorted(modes, key=lambda m: m.freq_hz)


def mode_from_eigenpair(lam: complex, psi: np.ndarray, mass_diag: np.ndarray, dofs: tuple[str, ...]) -> Mode:
    """A :class:`Mode` from one eigenvalue of the first-order system and the displacement
    part ``psi`` of its eigenvector, labelled by the DOF with the largest kinetic energy."""
    # Rotate to the phase that makes the shape as real as possible, then normalise.
    k = np.argmax(np.abs(psi))
    real = (psi * np.exp(-1j * np.angle(psi[k]))).real
    real = real / real[np.argmax(np.abs(real))]
    e = mass_diag * np.abs(psi) ** 2
    e = e / e.sum()
    return Mode(dof=dofs[int(np.argmax(e))], freq_hz=float(abs(lam) / (2 * np.pi)),
                damping_ratio=float(min(1.0, -lam.real / abs(lam))), shape=real, energy=dict(zip(dofs, e)))


def format_modes(modes: list[Mode]) -> str:
    """A plain-text table of modes for people."""
    names = list(modes[0].energy) if modes else list(DOFS)   # 4 or 6 DOFs, as analysed
    lines = [f"{'mode':>4}  {'dof':<6} {'freq [Hz]':>10} {'damping [%]':>12}   energy {'/'.join(names)} [%]"]
    for i, m in enumerate(modes, 1):
        en = "/".join(f"{100 * m.energy[d]:.0f}" for d in names)
        lines.append(f"{i:>4}  {m.dof:<6} {m.freq_hz:>10.3f} {100 * m.damping_ratio:>12.2f}   {en}")
    return "\n".join(lines)


def hammer_pulse(t: np.ndarray, t0: float, amplitude: float, contact: float = 0.005) -> np.ndarray:
    """Half-sine hammer force, N: ``amplitude`` peak, ``contact`` s long (thesis Figure 69: ~5 ms)."""
    s = (np.asarray(t) - t0) / contact
    return np.where((s >= 0) & (s <= 1), amplitude * np.sin(np.pi * np.clip(s, 0, 1)), 0.0)


def impulse_response(params: ScreenParams, *, corner: str = "F2R", direction=(1.0, 0.0, 1.0),
                     impacts: tuple[float, ...] = (1.0,), amplitude: float = 2000.0,
                     contact: float = 0.005, duration: float = 10.0, fs: float = 1200.0,
                     dofs: int = 4, point=None) -> tuple[np.ndarray, Response]:
    """Simulated modal-hammer test on the linear model.

    Parameters
    ----------
    params : ScreenParams
    corner : str
        Corner hit, one of ``CORNERS``; ignored where ``point`` is given.
    direction : (float, float, float)
        Direction of the blow ``(x, y, z)``; normalised.  The default excites all 4 DOFs,
        like the thesis's validation impulse at F2R.
    impacts : tuple of float
        Impact times, s.
    amplitude, contact : float
        Peak force (N) and contact time (s) of each half-sine blow.
    duration, fs : float
        Record length (s) and rate (Hz).
    dofs : {4, 6}
        The linear model's DOFs (:func:`modal_analysis`); with 4 a blow's lateral part is lost.
    point : (float, float, float), optional
        Point hit, m from the centre of gravity ``(x, y, z)``, as the campaign's hammer record
        gives it (``campaign.hammer.point``); by default the ``corner``'s mount.

    Returns
    -------
    force : ndarray, shape (n,)
        Hammer force, N.
    response : Response
        Motion; corner accelerations in ``response.acc`` (m/s²).
    """
    if corner not in CORNERS:
        raise ValueError(f"unknown corner {corner!r}; expected one of {CORNERS}")
    model = linear_model(params, dofs)
    r = corner_positions(params)[CORNERS.index(corner)] if point is None else np.asarray(point, dtype=float)
    if r.shape != (3,):
        raise ValueError(f"hammer point must be (x, y, z) in m from the CG, got shape {r.shape}")
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)

    def blows(t):
        return sum(hammer_pulse(t, ti, amplitude, contact) for ti in impacts)

    def force(t):
        return generalized_force(r, blows(t)[:, None] * d[None, :], dofs)

    resp = simulate_exact(model, force, duration, fs)
    return blows(resp.t), resp
