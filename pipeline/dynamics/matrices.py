"""Mass, stiffness and damping matrices, and the gravity preload."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.dynamics.kinematics import corner_matrix, corner_positions, generalized_force, sensor_jacobian
from pipeline.dynamics.params import ScreenParams
from pipeline.names import CORNERS


@dataclass(frozen=True)
class LinearModel:
    """``M q'' + C q' + K q = Q(t) + Q_g`` for one parameter set (small angles, Appendix F).

    Attributes
    ----------
    M, K, C : ndarray, shape (n, n)
        Mass (kg, kg·m²), stiffness (N/m, N·m/rad) and damping matrices; ``n`` is 4 for
        the thesis's model ``(x, z, theta, phi)`` and 6 for the rigid body
        ``(x, y, z, theta, phi, psi)``.
    J : ndarray, shape (8, n)
        Sensor-channel Jacobian (``SENSOR_CHANNELS`` order).
    q_static : ndarray, shape (n,)
        Static equilibrium under gravity, from the unloaded position.
    """

    params: ScreenParams
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    J: np.ndarray
    q_static: np.ndarray

    @property
    def dofs(self) -> int:
        return self.M.shape[0]

    @property
    def static_deflection(self) -> dict[str, float]:
        """Static compression of each corner's isolator under gravity, m (positive = compressed)."""
        z = self.J[0::2] @ self.q_static
        return {c: float(-v) for c, v in zip(CORNERS, z)}

    @property
    def state_matrix(self) -> np.ndarray:
        """First-order system matrix ``A`` for the state ``(q, q')``, shape (2n, 2n)."""
        Minv = np.linalg.inv(self.M)
        n = self.M.shape[0]
        return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ self.K, -Minv @ self.C]])


def stiffness_damping(p: ScreenParams, dofs: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """``K = sum_i J_i^T diag(kx, [ky,] kz) J_i`` and the same for ``C`` (scaled by ``zeta``).

    The 4-DOF model has no lateral coordinate, so the shear ``ky`` enters only with 6 DOFs.

    Returns
    -------
    K, C : ndarray, shape (dofs, dofs)
    """
    iso = p.isolators
    r = corner_positions(p)
    return corner_matrix(r, iso.kx, iso.ky, iso.kz, dofs), p.zeta * corner_matrix(r, iso.cx, iso.cy, iso.cz, dofs)


def gravity_force(p: ScreenParams, dofs: int = 4) -> np.ndarray:
    """Generalised gravity load: weight at the CG, so no moment about it. Shape (dofs,)."""
    return generalized_force(np.zeros(3), np.array([0.0, 0.0, -p.mass * p.g]), dofs)


def linear_model(p: ScreenParams, dofs: int = 4) -> LinearModel:
    """Assemble the linear model of a validated parameter set.

    Parameters
    ----------
    dofs : {4, 6}
        4: the thesis's ``(x, z, theta, phi)`` model (Appendix F); 6: the rigid body with
        lateral bounce and yaw too, held by the isolators' shear ``ky`` and needing ``Jz``.
    """
    p.validate()
    M = p.mass_matrix6 if dofs == 6 else p.mass_matrix
    K, C = stiffness_damping(p, dofs)
    eig = np.linalg.eigvalsh(K)
    if eig.min() <= 1e-9 * eig.max():
        raise ValueError(f"screen {p.name!r}: stiffness matrix is singular; the isolators do not restrain all {dofs} DOFs")
    q_static = np.linalg.solve(K, gravity_force(p, dofs))
    return LinearModel(params=p, M=M, K=K, C=C, J=sensor_jacobian(p, dofs), q_static=q_static)
