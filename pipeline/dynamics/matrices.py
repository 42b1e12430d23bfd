"""Mass, stiffness and damping matrices, and the gravity preload."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.dynamics.kinematics import corner_positions, point_jacobian, sensor_jacobian
from pipeline.dynamics.params import ScreenParams
from pipeline.names import CORNERS


@dataclass(frozen=True)
class LinearModel:
    """``M q'' + C q' + K q = Q(t) + Q_g`` for one parameter set (small angles, Appendix F).

    Attributes
    ----------
    M, K, C : ndarray, shape (4, 4)
        Mass (kg, kg·m²), stiffness (N/m, N·m/rad) and damping matrices.
    J : ndarray, shape (8, 4)
        Sensor-channel Jacobian (``SENSOR_CHANNELS`` order).
    q_static : ndarray, shape (4,)
        Static equilibrium under gravity, from the unloaded position.
    """

    params: ScreenParams
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    J: np.ndarray
    q_static: np.ndarray

    @property
    def static_deflection(self) -> dict[str, float]:
        """Static compression of each corner's isolator under gravity, m (positive = compressed)."""
        z = self.J[0::2] @ self.q_static
        return {c: float(-v) for c, v in zip(CORNERS, z)}

    @property
    def state_matrix(self) -> np.ndarray:
        """First-order system matrix ``A`` for the state ``(q, q')``, shape (8, 8)."""
        Minv = np.linalg.inv(self.M)
        n = self.M.shape[0]
        return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ self.K, -Minv @ self.C]])


def stiffness_damping(p: ScreenParams) -> tuple[np.ndarray, np.ndarray]:
    """``K = sum_i J_i^T diag(kx, kz) J_i`` and the same for ``C`` (scaled by ``zeta``).

    Returns
    -------
    K, C : ndarray, shape (4, 4)
    """
    iso = p.isolators
    K = np.zeros((4, 4))
    C = np.zeros((4, 4))
    for i, r in enumerate(corner_positions(p)):
        J = point_jacobian(r)
        jx, jz = J[0], J[2]
        K += iso.kx[i] * np.outer(jx, jx) + iso.kz[i] * np.outer(jz, jz)
        C += iso.cx[i] * np.outer(jx, jx) + iso.cz[i] * np.outer(jz, jz)
    return K, p.zeta * C


def gravity_force(p: ScreenParams) -> np.ndarray:
    """Generalised gravity load: weight at the CG, so no moment about it. Shape (4,)."""
    return np.array([0.0, -p.mass * p.g, 0.0, 0.0])


def linear_model(p: ScreenParams) -> LinearModel:
    """Assemble the linear model of a validated parameter set."""
    p.validate()
    K, C = stiffness_damping(p)
    eig = np.linalg.eigvalsh(K)
    if eig.min() <= 1e-9 * eig.max():
        raise ValueError(f"screen {p.name!r}: stiffness matrix is singular; the isolators do not restrain all 4 DOFs")
    q_static = np.linalg.solve(K, gravity_force(p))
    return LinearModel(params=p, M=p.mass_matrix, K=K, C=C, J=sensor_jacobian(p), q_static=q_static)
