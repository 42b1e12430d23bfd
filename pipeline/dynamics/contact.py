"""Compression-only isolators: the linear model whose mounts cannot pull (the screen 'jumps').

The linear model (:mod:`pipeline.dynamics.matrices`) lets every isolator carry tension.
Through the start and stop resonances of a soft screen its corners rise further than their
static compression, i.e. above the unloaded mount: the rubber and Resatec test screens do
(upward excursion ~21 mm against ~9 mm of compression for the calibrated rubber screen).
A rubber buffer or a seated coil spring carries no tension, so there the corner leaves its
mount: no vertical force.  Its shear springs stay engaged (measured from the unloaded
position): dropping them in flight and re-engaging them from there after the screen has
drifted laterally puts 0.5 kx ux^2 + 0.5 ky uy^2 into the screen at every landing, an
energy source without bound (16 % of the rubber training runs flew off in the run-down).

This engine integrates

    M q'' + C q' + K q = Q(t) + Q_g + sum_c L_c(q, q') J_cz^T (k_cz (J_cz q) + c_cz (J_cz q'))

where ``L_c`` is 1 while corner ``c`` is above its unloaded position (``uz > 0``) or its
linear support force ``-(kz uz + cz uz')`` would be negative (it would pull; the damper of a
mount springing back cannot hold the screen down either), and 0 otherwise: the sum takes back that corner's
vertical (z) isolator force only; its shear (x, y) springs stay engaged.  While every corner stays loaded it is the linear model, term for
term; the tangent (dynamic) stiffness sets where the force reaches zero.

Which kinds may lift is the caller's choice (``kinds``): the scenarios let rubber and coil
mounts lift and keep the Resatec linear, because its preloaded torsion arms stay loaded far
beyond the static compression (Appendix B: secant 90 N/mm against 266 N/mm dynamic).

A Resatec corner can instead follow the virtual rig's softplus law (``softplus``; the law
of :func:`pipeline.rig.isolators.vertical_force`): ``F(d) = ka s softplus((d - d0) / s)`` of
the compression ``d``, reshaped by :func:`pipeline.rig.isolators.at_operating_point` so that
it carries the corner's static load at its static (secant) compression ``W / kz_static``
(``Isolators.dyn_ratio``) with the linear model's ``kz`` as its tangent there.  Small
motions about the static position are the linear model's; large ones soften as the arms
unload, and the vertical damper fades with them, as in the rig.  The shear springs stay
linear.

No library integrates a switched system like this at this speed: a numba-compiled
classical RK4 at the output step, written here.  The exact engine remains the one for
the linear model.
"""

from __future__ import annotations

from typing import Sequence

import numba
import numpy as np

from pipeline.dynamics.engines import ForceFn, Response, half_step_force, time_grid
from pipeline.dynamics.kinematics import corner_positions, point_jacobian
from pipeline.dynamics.matrices import LinearModel, gravity_force
from pipeline.names import CORNERS
from pipeline.rig.isolators import IsolatorLaw, at_operating_point

SOFTPLUS_KINDS = ("resatec",)      # kinds with a softplus law in the rig (pipeline.rig.isolators)


# softplus corners whose arms are this many smoothing lengths past their preload carry
# under 5 % of ka s: reported as lifted
_SOFT_LIFTED_X = -3.0


@numba.njit(cache=True, nogil=True)
def softplus_support(d, d_rate, ka, d0, s, cz):  # pragma: no cover - compiled
    """Vertical force (N, up on the screen) of a softplus mount at compression ``d`` (m) and
    compression rate ``d_rate`` (m/s), and its argument ``x = (d - d0) / s``.

    ``ka s softplus(x)`` is :func:`pipeline.rig.isolators.vertical_force`; the damper fades
    as the rig's does, with ``sigmoid(x + 4)``.
    """
    x = (d - d0) / s
    sp = np.log1p(np.exp(-abs(x))) + max(x, 0.0)      # softplus without overflow
    on = 0.5 * (1.0 + np.tanh(0.5 * x + 2.0))
    return ka * s * sp + on * cz * d_rate, x


@numba.njit(cache=True, nogil=True)
def _accel(q, v, F, Minv, K, C, Qg, Jc, kc, cc, can_lift, soft, lift, rhs, a):  # pragma: no cover - compiled
    """``a = M^-1 (F + Q_g - K q - C v + lifted corners' linear forces + softplus corrections)``;
    scratch ``rhs``, out ``a``, ``lift``.  ``soft`` (4, 5): per corner ``ka, d0, s, d_static,
    uz_static`` of its softplus law, ``ka = 0`` where the corner has none."""
    n = q.size
    for i in range(n):
        s = F[i] + Qg[i]
        for j in range(n):
            s -= K[i, j] * q[j] + C[i, j] * v[j]
        rhs[i] = s
    for c in range(Jc.shape[0]):
        lift[c] = 0.0
        if soft[c, 0] > 0.0:
            uz = 0.0
            vz = 0.0
            for j in range(n):
                uz += Jc[c, 2, j] * q[j]
                vz += Jc[c, 2, j] * v[j]
            # compression grows as the corner moves down from its static position
            fz, x = softplus_support(soft[c, 3] + soft[c, 4] - uz, -vz, soft[c, 0], soft[c, 1], soft[c, 2], cc[c, 2])
            if x < _SOFT_LIFTED_X:
                lift[c] = 1.0
            f = kc[c, 2] * uz + cc[c, 2] * vz + fz       # take back the linear spring, apply the law
            for j in range(n):
                rhs[j] += Jc[c, 2, j] * f
            continue
        if not can_lift[c]:
            continue
        uz = 0.0
        vz = 0.0
        for j in range(n):
            uz += Jc[c, 2, j] * q[j]
            vz += Jc[c, 2, j] * v[j]
        # off its mount (above the unloaded length), or the support force -(kz uz + cz vz) would pull
        if uz > 0.0 or kc[c, 2] * uz + cc[c, 2] * vz > 0.0:
            lift[c] = 1.0
            # vertical only: the shear grip is kept; releasing it and re-engaging it from the
            # unloaded position after a lateral drift in flight injects 0.5 k u^2 per landing
            for d in range(2, 3):
                u = 0.0
                w = 0.0
                for j in range(n):
                    u += Jc[c, d, j] * q[j]
                    w += Jc[c, d, j] * v[j]
                f = kc[c, d] * u + cc[c, d] * w
                for j in range(n):
                    rhs[j] += Jc[c, d, j] * f
    for i in range(n):
        s = 0.0
        for j in range(n):
            s += Minv[i, j] * rhs[j]
        a[i] = s


@numba.njit(cache=True, nogil=True)
def _rk4_contact(F_half, h, q0, v0, Minv, K, C, Qg, Jc, kc, cc, can_lift, soft, Q, V, A, LIFT):  # pragma: no cover - compiled
    """Classical RK4 on the output grid; ``F_half`` holds the force at every half step."""
    N = Q.shape[0]
    n = q0.size
    q = q0.copy()
    v = v0.copy()
    lift = np.zeros(Jc.shape[0])
    scratch = np.zeros(Jc.shape[0])
    rhs = np.empty(n)
    a1 = np.empty(n)
    a2 = np.empty(n)
    a3 = np.empty(n)
    a4 = np.empty(n)
    qs = np.empty(n)
    v2 = np.empty(n)
    v3 = np.empty(n)
    v4 = np.empty(n)
    for k in range(N):
        _accel(q, v, F_half[2 * k], Minv, K, C, Qg, Jc, kc, cc, can_lift, soft, lift, rhs, a1)
        Q[k] = q
        V[k] = v
        A[k] = a1
        LIFT[k] = lift
        if k == N - 1:
            break
        for i in range(n):
            qs[i] = q[i] + 0.5 * h * v[i]
            v2[i] = v[i] + 0.5 * h * a1[i]
        _accel(qs, v2, F_half[2 * k + 1], Minv, K, C, Qg, Jc, kc, cc, can_lift, soft, scratch, rhs, a2)
        for i in range(n):
            qs[i] = q[i] + 0.5 * h * v2[i]
            v3[i] = v[i] + 0.5 * h * a2[i]
        _accel(qs, v3, F_half[2 * k + 1], Minv, K, C, Qg, Jc, kc, cc, can_lift, soft, scratch, rhs, a3)
        for i in range(n):
            qs[i] = q[i] + h * v3[i]
            v4[i] = v[i] + h * a3[i]
        _accel(qs, v4, F_half[2 * k + 2], Minv, K, C, Qg, Jc, kc, cc, can_lift, soft, scratch, rhs, a4)
        for i in range(n):
            q[i] += h / 6.0 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i])
            v[i] += h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i])


def corner_arrays(model: LinearModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-corner Jacobians (4, 3, n), stiffness and damping along (x, y, z), each (4, 3).

    The same point springs :func:`pipeline.dynamics.kinematics.corner_matrix` sums into
    ``K`` and ``C`` (no lateral spring in the 4-DOF model), so the correction of a lifted
    corner removes exactly its share of the linear model.
    """
    p = model.params
    iso = p.isolators
    n = model.dofs
    Jc = np.stack([point_jacobian(r, n) for r in corner_positions(p)])
    ky = np.asarray(iso.ky, float) if n == 6 else np.zeros(4)
    kc = np.column_stack([np.asarray(iso.kx, float), ky, np.asarray(iso.kz, float)])
    cy = np.asarray(iso.cy, float) if n == 6 else np.zeros(4)
    cc = p.zeta * np.column_stack([np.asarray(iso.cx, float), cy, np.asarray(iso.cz, float)])
    return Jc, kc, cc


def softplus_laws(model: LinearModel, kinds: Sequence[str] = ()) -> np.ndarray:
    """Per-corner softplus laws of the corners whose kind is in ``kinds``, shape (4, 5).

    Row ``c`` holds ``ka`` (N/m, the asymptotic stiffness), ``d0`` and ``s`` (m) of the rig's
    law (:func:`pipeline.rig.isolators.at_operating_point` at the corner's static load ``W``,
    compression ``W / kz_static`` and tangent ``kz``), the static compression (m) and the
    corner's vertical displacement ``uz`` (m) in the linear model's static equilibrium;
    ``ka = 0``: the corner keeps the linear law.  The static load is the linear model's, so
    the screen rests where the linear model rests.
    """
    bad = sorted(set(kinds) - set(SOFTPLUS_KINDS))
    if bad:
        raise ValueError(f"softplus law: only {list(SOFTPLUS_KINDS)} mounts have one, got {bad}")
    Jc, kc, _ = corner_arrays(model)
    iso = model.params.isolators
    out = np.zeros((4, 5))
    out[:, 2] = 1.0
    for c, (kind, ratio) in enumerate(zip(iso.kind, iso.dyn_ratio)):
        if kind not in kinds:
            continue
        kz = float(kc[c, 2])
        uz = float(Jc[c, 2] @ model.q_static)
        load = -kz * uz
        if not (np.isfinite(ratio) and ratio > 1.0):
            raise ValueError(f"softplus {kind} law of isolators {iso.name!r} corner {CORNERS[c]}: needs the static "
                             f"secant below the dynamic kz (preset kz_static or dyn_ratio > 1, as `screenwatch "
                             f"calibrate` writes them), got kz / kz_static = {ratio!r}")
        if not load > 0:
            raise ValueError(f"softplus {kind} law of isolators {iso.name!r} corner {CORNERS[c]}: carries no "
                             f"static load ({load:.1f} N)")
        d_static = load * ratio / kz
        law = at_operating_point(IsolatorLaw(law=kind, kz=kz, kx=0.0, ky=0.0, cz=0.0, cx=0.0, cy=0.0,
                                             name=iso.name), load, d_static)
        out[c] = (law.kz, law.d0, law.s, d_static, uz)
    return out


def simulate_contact(model: LinearModel, force: ForceFn, duration: float, fs: float = 1200.0, *,
                     q0: np.ndarray | None = None, qd0: np.ndarray | None = None,
                     outputs: Sequence[str] = ("acc", "disp", "vel"),
                     kinds: Sequence[str] | None = None,
                     softplus: Sequence[str] = ()) -> tuple[Response, np.ndarray]:
    """Integrate the screen on compression-only isolators.

    Parameters
    ----------
    model : LinearModel
        The linear model (4 or 6 DOFs) whose isolators lose contact instead of pulling.
    force : callable
        ``force(t) -> ndarray (len(t), n)``, N and N·m, evaluated at every half output step.
    duration, fs : float
        Record length (s) and output rate (Hz); RK4 steps at ``1 / fs``.
    q0, qd0 : ndarray, shape (n,), optional
        Initial displacement from the unloaded position (m, rad) and velocity; default: at
        rest in the static equilibrium under gravity.
    outputs : sequence of {"acc", "disp", "vel"}
        Corner motions to return, as :func:`pipeline.dynamics.engines.simulate_exact`.
    kinds : sequence of str, optional
        Isolator kinds (``rubber``, ``coil``, ``resatec``) that can lift off; a corner of
        another kind keeps the linear law.  Default: every corner.
    softplus : sequence of str, optional
        Isolator kinds that follow the rig's softplus law instead (only ``resatec``; see
        :func:`softplus_laws`); their corners never switch, ``kinds`` does not apply to them.

    Returns
    -------
    response : Response
    lifted : ndarray, shape (n_samples, 4), bool
        Which corners had left their isolator at each output sample (``CORNERS`` order); a
        softplus corner counts as lifted below 5 % of its law's ``ka s``.
    """
    t = time_grid(duration, fs)
    h = 1.0 / fs
    n = model.dofs
    F_half = np.ascontiguousarray(half_step_force(force, t.size, h, n))
    Jc, kc, cc = corner_arrays(model)
    Qg = gravity_force(model.params, n)
    q_init = model.q_static.copy() if q0 is None else np.asarray(q0, float).copy()
    v_init = np.zeros(n) if qd0 is None else np.asarray(qd0, float).copy()
    Q = np.empty((t.size, n))
    V = np.empty((t.size, n))
    A = np.empty((t.size, n))
    lift = np.empty((t.size, 4))
    kind = model.params.isolators.kind
    can_lift = np.array([kinds is None or k in kinds for k in kind], dtype=np.bool_)
    soft = softplus_laws(model, softplus)
    _rk4_contact(F_half, h, q_init, v_init, np.linalg.inv(model.M), model.K, model.C, Qg, Jc, kc, cc, can_lift,
                 soft, Q, V, A, lift)
    J = model.J
    want = set(outputs)
    return (Response(t=t, q=Q, qd=V, qdd=A,
                     disp=Q @ J.T if "disp" in want else None,
                     vel=V @ J.T if "vel" in want else None,
                     acc=A @ J.T if "acc" in want else None),
            lift.astype(bool))
