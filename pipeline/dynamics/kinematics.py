"""Corner kinematics: where each isolator sits and how the rigid body moves it.

This is the one place the corner geometry lives.  Every stiffness, damping and force
term of the model is mapped through these Jacobians (virtual work), so the linear
stiffness and damping matrices come out as ``J^T diag(k) J``: symmetric and positive
(semi-)definite by construction.

Why not transcribe Eq. 18-21 of the thesis: the printed equations contain slips that the
virtual-work derivation removes.  Each discrepancy, checked against our derivation:

1. Eq. 10/11 build ``A, B`` from ``a`` (CG to F2) but use them for the F1 corners, and
   ``C, D`` (from ``b``, CG to F1) for F2.  Eq. 20 pairs them the other way round
   (F1 with ``b'``, built from ``C, D``).  Here the corner at distance ``a`` is F2,
   as Table 21 defines ``a``.
2. Eq. 19 and Eq. 21 use ``C_F1Rx`` for the vertical damper of F1R; it must be ``C_F1Rz``.
   Eq. 20 does the same in its first vertical damping term.
3. Eq. 20/21 add the spring and damper moments with a positive sign; a restoring moment
   opposes the rotation, so with ``f = -k u`` the moment is ``J_theta^T f`` (negative
   for positive rotation).  Our K is positive definite, the printed signs would not be.
4. Section 2.3.2.1 says a positive vertical force left of the CG gives a negative roll
   moment, while Eq. 29 adds ``+F sin(alpha) g_i`` for ``g_i > 0`` on the left.  With
   the thesis's own kinematics (``z_F1L = z_F1 + w/2 phi``) a force on the left does
   positive work on positive roll, so Eq. 29's sign is the right one; we use virtual work.
5. Eq. 16/17's large-angle moment arms drop the coupling of roll with the ``c`` offset
   in the x direction; we rotate the full corner vector with ``R_y(theta) R_x(phi)``.
"""

from __future__ import annotations

import numpy as np

from pipeline.dynamics.params import ScreenParams
from pipeline.names import CORNERS, SENSOR_CHANNELS


def corner_positions(p: ScreenParams) -> np.ndarray:
    """Isolator positions relative to the CG in the world frame at rest, m.

    Returns
    -------
    ndarray, shape (4, 3)
        Rows in ``CORNERS`` order, columns ``(x, y, z)``.
    """
    sx, sz = p.cg_shift
    rows = []
    for corner in CORNERS:
        along = (p.a if corner.startswith("F2") else -p.b) - sx
        lateral = p.w / 2.0 if corner.endswith("L") else -p.w / 2.0
        rows.append((along, lateral, -p.c - sz))
    body = np.array(rows)
    # The deck is tilted by beta about y, discharge end down: the same rotation as a
    # pitch of +beta, which is how the thesis's A, B, C, D arise (Eq. 11).
    beta = np.deg2rad(p.beta_deg)
    cb, sb = np.cos(beta), np.sin(beta)
    world = body.copy()
    world[:, 0] = body[:, 0] * cb + body[:, 2] * sb
    world[:, 2] = -body[:, 0] * sb + body[:, 2] * cb
    return world


def point_jacobian(r: np.ndarray, dofs: int = 4) -> np.ndarray:
    """Small-angle Jacobian of a body point's (x, y, z) motion w.r.t. ``q``.

    Parameters
    ----------
    r : ndarray, shape (3,)
        Point relative to the CG, m.
    dofs : {4, 6}
        4: ``q = (x, z, theta, phi)``, the thesis's model; 6: ``q = (x, y, z, theta, phi,
        psi)``, the rigid body with lateral bounce and yaw as well.

    Returns
    -------
    ndarray, shape (3, dofs)
        ``du = J dq``: the rigid-body motion ``u = (x, y, z) + (phi, theta, psi) x r``
        (``y`` and ``psi`` held at zero in the 4-DOF model).
    """
    rx, ry, rz = r
    if dofs == 6:
        return np.array([
            [1.0, 0.0, 0.0, rz, 0.0, -ry],
            [0.0, 1.0, 0.0, 0.0, -rz, rx],
            [0.0, 0.0, 1.0, -rx, ry, 0.0],
        ])
    if dofs != 4:
        raise ValueError(f"the rigid-body model has 4 or 6 DOFs, got dofs={dofs!r}")
    return np.array([
        [1.0, 0.0, rz, 0.0],
        [0.0, 0.0, 0.0, -rz],
        [0.0, 1.0, -rx, ry],
    ])


def corner_matrix(corners: np.ndarray, kx, ky, kz, dofs: int = 4) -> np.ndarray:
    """``sum_i J_i^T diag(kx_i, ky_i, kz_i) J_i``: stiffness (or damping) of point springs at the corners.

    Parameters
    ----------
    corners : ndarray, shape (4, 3)
        Isolator positions relative to the CG, m.
    kx, ky, kz : sequence of 4 floats
        Per-corner stiffness along x, y, z, N/m (or damping, N s/m); the 4-DOF model has no
        lateral coordinate, so ``ky`` only enters with ``dofs=6``.

    Returns
    -------
    ndarray, shape (dofs, dofs)
    """
    K = np.zeros((dofs, dofs))
    for r, a, b, c in zip(corners, kx, ky, kz):
        J = point_jacobian(np.asarray(r, dtype=float), dofs)
        k = np.array([a, b if dofs == 6 else 0.0, c])
        K += J.T @ (k[:, None] * J)
    return K


def sensor_jacobian(p: ScreenParams, dofs: int = 4) -> np.ndarray:
    """Linear map from ``q`` to the 8 corner motions in ``SENSOR_CHANNELS`` order.

    Returns
    -------
    ndarray, shape (8, dofs)
    """
    rows = []
    for corner, r in zip(CORNERS, corner_positions(p)):
        J = point_jacobian(r, dofs)
        rows.append(J[2])  # z
        rows.append(J[0])  # x
    J8 = np.array(rows)
    assert [f"{c}_{d}" for c in CORNERS for d in ("z", "x")] == list(SENSOR_CHANNELS)
    return J8


def generalized_force(r: np.ndarray, force: np.ndarray, dofs: int = 4) -> np.ndarray:
    """Generalised force of a force applied at a body point (virtual work).

    Parameters
    ----------
    r : ndarray, shape (3,)
        Point of application relative to the CG, m.
    force : ndarray, shape (..., 3)
        Force vector(s) ``(Fx, Fy, Fz)`` in N.

    dofs : {4, 6}
        The model's generalised coordinates (:func:`point_jacobian`).

    Returns
    -------
    ndarray, shape (..., dofs)
        ``(Fx, Fz, M_theta, M_phi)`` in N and N·m; with 6 DOFs
        ``(Fx, Fy, Fz, M_theta, M_phi, M_psi)``.
    """
    return np.asarray(force) @ point_jacobian(np.asarray(r, dtype=float), dofs)


# --- large-angle kinematics -------------------------------------------------------

def corner_motion_nonlinear(r: np.ndarray, q: np.ndarray):
    """Large-angle corner displacements and Jacobians (Eq. 10-15 without small angles).

    The corner vector is rotated by ``R = R_y(theta) R_x(phi)``; written out in closed
    form because the RK4 engine calls this four times per step.

    Parameters
    ----------
    r : ndarray, shape (4, 3) or (B, 4, 3)
        Corner positions from :func:`corner_positions`.
    q : ndarray, shape (B, 4)
        Generalised coordinates of ``B`` runs.

    Returns
    -------
    u : ndarray, shape (B, 4, 2)
        Corner displacement ``(x, z)`` from the unloaded position, m.
    J : ndarray, shape (B, 4, 2, 4)
        ``du/dq`` of each corner.
    """
    r = np.broadcast_to(r, (q.shape[0], 4, 3))
    rx, ry, rz = r[..., 0], r[..., 1], r[..., 2]
    th, ph = q[:, 2:3], q[:, 3:4]
    ct, st, cp, sp = np.cos(th), np.sin(th), np.cos(ph), np.sin(ph)
    lat = sp * ry + cp * rz                       # z of the corner after the roll
    px = ct * rx + st * lat
    pz = -st * rx + ct * lat
    droll = cp * ry - sp * rz                     # d(lat)/d(phi)
    u = np.stack([q[:, 0:1] + px - rx, q[:, 1:2] + pz - rz], axis=-1)
    J = np.zeros(q.shape[:1] + (4, 2, 4))
    J[:, :, 0, 0] = 1.0
    J[:, :, 1, 1] = 1.0
    J[:, :, 0, 2], J[:, :, 1, 2] = pz, -px        # d/dtheta of (px, pz)
    J[:, :, 0, 3], J[:, :, 1, 3] = st * droll, ct * droll
    return u, J
