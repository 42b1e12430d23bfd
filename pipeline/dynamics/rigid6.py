"""The linearised 6-DOF rigid body on four isolators: modes the 4-DOF model cannot have.

The 4-DOF model (x, z, pitch, roll) has no lateral bounce or yaw, so its roll is held by
the vertical stiffness alone.  Measured roll modes on shear-stiff isolators sit well above
that (Table 8: roll/bounce 1.6-1.7), and the Resatec's RBM 3 at ~19 Hz is a yaw/lateral
mode (thesis Section 4.2).  This module gives the small-angle 6-DOF stiffness, damping
and modes about the static equilibrium; the calibration fits the rig's twin with it and
the rig's nonlinear twin (:mod:`pipeline.rig.twin`) linearises to it.

State ``q = (x, y, z, pitch, roll, yaw)`` of the CG; a body point ``r`` moves by
``u = (x, y, z) + (roll, pitch, yaw) x r`` (the same sign conventions as the 4-DOF model:
pitch about y, roll about x).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from pipeline.dynamics.kinematics import corner_matrix, point_jacobian
from pipeline.dynamics.modal import Mode, mode_from_eigenpair

DOFS6: tuple[str, ...] = ("x", "y", "z", "pitch", "roll", "yaw")
#: indices of the 4-DOF model's (x, z, pitch, roll) in the 6-DOF state
DOF4_IN_6 = (0, 2, 3, 4)
#: measured-mode labels that name a group of DOFs: the Resatec's RBM 3 is "yaw or lateral"
COMPOSITE: dict[str, tuple[str, ...]] = {"lateral": ("y", "yaw")}


def point_jacobian6(r: np.ndarray) -> np.ndarray:
    """``du = J dq`` of a body point ``r`` (3,), shape (3, 6), rows (x, y, z)."""
    return point_jacobian(r, dofs=6)


def corner_matrix6(corners: np.ndarray, kx: Sequence[float], ky: Sequence[float], kz: Sequence[float]) -> np.ndarray:
    """``sum_i J_i^T diag(kx_i, ky_i, kz_i) J_i``, shape (6, 6): :func:`pipeline.dynamics.kinematics.corner_matrix`."""
    return corner_matrix(corners, kx, ky, kz, dofs=6)


def modal_analysis6(mass: float, Jy: float, Jx: float, Jz: float, corners: np.ndarray,
                    k: tuple[Sequence[float], Sequence[float], Sequence[float]],
                    c: tuple[Sequence[float], Sequence[float], Sequence[float]] | None = None) -> list[Mode]:
    """Modes of the 6-DOF rigid body, sorted by frequency, each labelled by its dominant DOF.

    Parameters
    ----------
    mass, Jy, Jx, Jz : float
        kg and kg m² (pitch, roll, yaw inertias about the CG; products of inertia neglected
        as in the 4-DOF model).
    corners : ndarray, shape (4, 3)
        Isolator positions relative to the CG, m.
    k, c : (kx, ky, kz) per corner
        Tangent stiffness (N/m) and damping (N s/m) at the operating point; no damping:
        undamped modes.

    Returns
    -------
    list of Mode
        ``energy`` has the six DOFs of :data:`DOFS6`; ``shape`` has six components.
    """
    Mdiag = np.array([mass, mass, mass, Jy, Jx, Jz], float)
    K = corner_matrix6(corners, *k)
    C = np.zeros((6, 6)) if c is None else corner_matrix6(corners, *c)
    Minv = 1.0 / Mdiag
    A = np.block([[np.zeros((6, 6)), np.eye(6)], [-Minv[:, None] * K, -Minv[:, None] * C]])
    lam, V = np.linalg.eig(A)
    modes: list[Mode] = []
    for i in np.argsort(np.abs(lam)):
        li = lam[i]
        if li.imag <= 1e-12:
            continue                      # one of each conjugate pair; overdamped roots have no mode
        modes.append(mode_from_eigenpair(li, V[:6, i], Mdiag, DOFS6))
    return sorted(modes, key=lambda m: m.freq_hz)


def energy_in(mode: Mode, dof: str) -> float:
    """Kinetic-energy fraction of ``mode`` in ``dof`` or in a :data:`COMPOSITE` group."""
    return float(sum(mode.energy.get(d, 0.0) for d in COMPOSITE.get(dof, (dof,))))
