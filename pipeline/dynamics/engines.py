"""Time integration of the screen model.

Two engines, one contract (:class:`Response` on a uniform output grid):

- :func:`simulate_exact` — the linear model, exact for the model: modal
  decomposition of the first-order system ``s' = A s + B u`` and, per complex mode,
  the exact convolution over each output step with the forcing interpolated
  quadratically through the step's ends and midpoint.  The only approximation is that
  interpolation of a smooth force (error ~ (omega h)^4 / 2880 of its amplitude, 2e-8
  at 16 Hz and 1200 Hz); the modal recursions run as one numba-compiled scan.
- :func:`simulate_rk4` — fixed-step classical Runge-Kutta as in the thesis (step ``h``
  from Table 2/4/22), for the linear or the large-angle model, vectorised over a batch
  of parameter sets.

Both start from the static equilibrium under gravity unless told otherwise, and report
displacements from the unloaded position (so a corner above 0 has left its isolator).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numba
import numpy as np
import scipy.optimize

from pipeline.dynamics.kinematics import corner_motion_nonlinear, corner_positions
from pipeline.dynamics.matrices import LinearModel, gravity_force, linear_model
from pipeline.dynamics.params import ScreenParams

ForceFn = Callable[[np.ndarray], np.ndarray]


@dataclass
class Response:
    """Simulated motion on the output grid.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Time, s.
    q, qd, qdd : ndarray, shape (n, dofs)
        Generalised displacement (m, rad) from the unloaded position, velocity, acceleration
        (None from the exact engine when neither ``disp`` nor ``vel`` was asked for: an
        acceleration-only sweep gets the corner accelerations alone).
    disp, vel, acc : ndarray, shape (n, 8), or None when not asked for
        Corner motions in ``SENSOR_CHANNELS`` order, m, m/s, m/s².
    """

    t: np.ndarray
    q: np.ndarray | None
    qd: np.ndarray | None
    qdd: np.ndarray | None
    disp: np.ndarray | None
    vel: np.ndarray | None
    acc: np.ndarray | None


@numba.njit(cache=True, nogil=True)
def _scan(a, rr, ri, y0, yr, yi):  # pragma: no cover - compiled
    # Real arithmetic on split parts: the inputs arrive split from one real GEMM and the
    # outputs feed the next one split, so no complex array is ever assembled.
    B, m, N = rr.shape
    for b in range(B):
        for i in range(m):
            ar, ai = a[b, i].real, a[b, i].imag
            pr, pi = y0[b, i].real, y0[b, i].imag
            yr[b, i, 0] = pr
            yi[b, i, 0] = pi
            for k in range(N):
                pr, pi = ar * pr - ai * pi + rr[b, i, k], ar * pi + ai * pr + ri[b, i, k]
                yr[b, i, k + 1] = pr
                yi[b, i, k + 1] = pi


def linear_recurrence(a: np.ndarray, r: np.ndarray, y0: np.ndarray, r_imag: np.ndarray | None = None) -> np.ndarray:
    """Solve ``y[k] = a * y[k-1] + r[k-1]`` for many independent poles at once.

    Parameters
    ----------
    a : ndarray, shape (m,)
        Complex poles, ``|a| <= 1``.
    r : ndarray, shape (m, N)
        Inputs (or their real part, with ``r_imag`` the imaginary part).
    y0 : ndarray, shape (m,)
        Initial values.

    Returns
    -------
    ndarray, shape (m, N + 1)
        ``y[:, 0] = y0``.

    Notes
    -----
    ``scipy.signal.lfilter`` does this one pole per call, with complex arithmetic, and
    that dominated the engine's time; the loop is compiled with numba instead (no
    library scans many distinct first-order recurrences together).
    """
    r = np.asarray(r)
    rr, ri = (r.real, r.imag) if r_imag is None else (r, r_imag)
    m, N = rr.shape
    yr, yi = np.empty((2, 1, m, N + 1))
    _scan(np.asarray(a, complex)[None], np.asarray(rr, float)[None], np.asarray(ri, float)[None],
          np.asarray(y0, complex)[None], yr, yi)
    return yr[0] + 1j * yi[0]


def time_grid(duration: float, fs: float) -> np.ndarray:
    """Output times ``0, 1/fs, ..., duration`` (s) of every engine, shape (round(duration fs) + 1,)."""
    if not np.isfinite(duration) or duration <= 0:
        raise ValueError(f"duration must be positive, got {duration!r}")
    if not np.isfinite(fs) or fs <= 0:
        raise ValueError(f"output rate fs must be positive, got {fs!r}")
    n = int(round(duration * fs)) + 1
    return np.arange(n) / fs


def _hold_coefficients(lam: np.ndarray, h: float) -> np.ndarray:
    """Weights of ``int_0^h exp(lam (h - s)) u(s) ds`` for u sampled at 0, h/2, h.

    Quadratic (Lagrange) interpolation of u; the integral of each basis function times
    the exponential is taken by 12-point Gauss-Legendre, exact to rounding for the
    |lam h| < 1 of any sensible output rate.  Returns shape (len(lam), 3).
    """
    x, wq = np.polynomial.legendre.leggauss(12)
    s = 0.5 * h * (x + 1.0)
    wq = 0.5 * h * wq
    L = np.stack([2 * (s - h / 2) * (s - h) / h**2, -4 * s * (s - h) / h**2, 2 * s * (s - h / 2) / h**2])
    kern = np.exp(np.outer(lam, h - s))          # (modes, nodes)
    return (kern * wq) @ L.T


def _modal_basis(model: LinearModel):
    A = model.state_matrix
    lam, V = np.linalg.eig(A)
    Vinv = np.linalg.inv(V)
    n = model.M.shape[0]
    B = np.vstack([np.zeros((n, n)), np.linalg.inv(model.M)])
    pairs = np.flatnonzero(lam.imag > 0)
    if 2 * pairs.size == lam.size:
        # Underdamped: each conjugate pair contributes twice the real part of one member.
        return lam[pairs], V[:, pairs], Vinv[pairs] @ B, Vinv[pairs], 2.0
    return lam, V, Vinv @ B, Vinv, 1.0


def half_step_force(force: ForceFn, n: int, h: float, dofs: int = 4) -> np.ndarray:
    """Force at every output step's start, midpoint and end: ``force(t)`` on the half-step
    grid ``0, h/2, ..., (n - 1) h``, shape (2 n - 1, dofs), its shape checked."""
    t_half = np.arange(2 * n - 1) * (h / 2.0)
    u_half = np.asarray(force(t_half), dtype=float)
    if u_half.shape != (t_half.size, dofs):
        raise ValueError(f"force(t) must return shape (len(t), {dofs}) for the {dofs}-DOF model, got {u_half.shape}")
    return u_half


def _forcing_samples(force: ForceFn, n: int, h: float, dofs: int = 4) -> np.ndarray:
    """:func:`half_step_force` stacked as (3 dofs, n-1): start, midpoint, end of each step.

    Time runs along the last axis throughout this engine: OpenBLAS multiplies
    (small x small) @ (small x n) an order of magnitude faster than (n x small) @ (small x small).
    """
    u_half = half_step_force(force, n, h, dofs).T   # a free view when the force was assembled time-last
    return np.vstack([u_half[:, 0:-1:2], u_half[:, 1::2], u_half[:, 2::2]])


def simulate_exact(model: LinearModel, force: ForceFn, duration: float, fs: float = 1200.0, *,
                   q0: np.ndarray | None = None, qd0: np.ndarray | None = None,
                   outputs: Sequence[str] = ("acc", "disp", "vel")) -> Response:
    """Exact-discretisation engine for the linear model.

    Parameters
    ----------
    model : LinearModel
    force : callable
        ``force(t) -> ndarray (len(t), n)``: generalised excitation (N, N·m) at times t (s),
        ``n`` the model's DOFs (4 or 6).
    duration : float
        Record length, s.
    fs : float
        Output rate, Hz.
    q0, qd0 : ndarray, shape (n,), optional
        Initial displacement from the unloaded position and velocity; default: at rest in
        the static equilibrium under gravity.
    outputs : sequence of {"acc", "disp", "vel"}
        Corner motions to return; the others are ``None`` (a dataset needs only ``acc``).

    Returns
    -------
    Response
    """
    t = time_grid(duration, fs)
    nd = model.dofs
    U3 = _forcing_samples(force, t.size, 1.0 / fs, nd)                                  # (3 nd, n-1)
    s0 = np.concatenate([
        (np.zeros(nd) if q0 is None else np.asarray(q0, float) - model.q_static),
        (np.zeros(nd) if qd0 is None else np.asarray(qd0, float)),
    ])
    return _exact_group([model], U3, t, outputs, [s0])[0]


def _exact_group(models: Sequence[LinearModel], U3: np.ndarray, t: np.ndarray, outputs: Sequence[str],
                 s0s: Sequence[np.ndarray], work: dict | None = None, bases: Sequence | None = None) -> list[Response]:
    """Runs that share one forcing: one GEMM projects it on every run's modes, one compiled
    scan advances them, and one GEMM per run reads all its outputs off ``[modes; u; 1]``.

    ``work`` keeps the scratch arrays between calls: refilling memory already touched
    is several times cheaper than faulting in fresh pages on every group.
    """
    h = t[1] - t[0]
    n, B = t.size, len(models)
    nd = models[0].dofs
    if any(m.dofs != nd for m in models):
        raise ValueError("runs grouped together must have the same number of DOFs")
    bases = [_modal_basis(m) for m in models] if bases is None else bases
    nm = bases[0][0].size
    if any(b[0].size != nm for b in bases):
        raise ValueError("runs grouped together must have the same number of modal states")
    G = []
    for lam, V, W, Vinv, factor in bases:
        c = _hold_coefficients(lam, h)                                          # (modes, 3)
        g = np.hstack([W * c[:, :1], W * c[:, 1:2], W * c[:, 2:]])              # (modes, 3 nd)
        G += [g.real, g.imag]
    work = {} if work is None else work
    nrow = 2 * nm + nd + 1                             # modal states (re, im), u (nd), ones
    if work.get("shape") != (B, nrow, n):
        work.update(shape=(B, nrow, n), RR=np.empty((B * 2 * nm, n - 1)), X=np.empty((B, nrow, n)))
        work["X"][:, 2 * nm + nd] = 1.0
    RR, X = work["RR"], work["X"]
    np.matmul(np.vstack(G), U3, out=RR)
    RR = RR.reshape(B, 2, nm, n - 1)
    a = np.stack([np.exp(b[0] * h) for b in bases])
    eta0 = np.stack([b[3] @ s0 for b, s0 in zip(bases, s0s)])
    _scan(a, RR[:, 0], RR[:, 1], eta0, X[:, :nm], X[:, nm:2 * nm])
    X[:, 2 * nm:2 * nm + nd, :-1] = U3[:nd]
    X[:, 2 * nm:2 * nm + nd, -1] = U3[2 * nd:, -1]
    full = "disp" in outputs or "vel" in outputs
    out = []
    for model, (lam, V, W, Vinv, factor), Xb in zip(models, bases, X):
        # Each output is a fixed linear map of [eta; u; 1].  q'' is the lower half of
        # s' = A s + B u, i.e. V diag(lam) eta + B u in modal form, which skips K q + C q'.
        Minv, J = np.linalg.inv(model.M), model.J
        Vl = factor * V[nd:] * lam
        Pqdd = np.hstack([Vl.real, -Vl.imag, Minv, np.zeros((nd, 1))])
        Ps = np.hstack([factor * V.real, -factor * V.imag, np.zeros((2 * nd, nd)),
                        np.concatenate([model.q_static, np.zeros(nd)])[:, None]])    # q, q' rows
        rows = {"qdd": Pqdd} if full else {}
        if "acc" in outputs:
            rows["acc"] = J @ Pqdd
        if full:
            rows["q"], rows["qd"] = Ps[:nd], Ps[nd:]
        if "disp" in outputs:
            rows["disp"] = J @ Ps[:nd]
        if "vel" in outputs:
            rows["vel"] = J @ Ps[nd:]
        Z = np.vstack(list(rows.values())) @ Xb                                  # (rows, n)
        got, i = {}, 0
        for k, P in rows.items():
            got[k], i = Z[i:i + P.shape[0]].T, i + P.shape[0]
        out.append(Response(t=t, q=got.get("q"), qd=got.get("qd"), qdd=got.get("qdd"),
                            disp=got.get("disp"), vel=got.get("vel"), acc=got.get("acc")))
    return out


# Runs per shared GEMM and scan: ~17 MB of modal states each for a 110 s record at 1200 Hz.
_GROUP = 16


def simulate_exact_batch(models: Sequence[LinearModel], forces: Sequence[ForceFn], duration: float,
                         fs: float = 1200.0, outputs: Sequence[str] = ("acc", "disp", "vel")) -> list[Response]:
    """:func:`simulate_exact` over many parameter sets in one call.

    Consecutive runs that share a force function (the same object, or equal frozen
    excitations) share its evaluation and are advanced together, which is most of the
    work saved for a stiffness sweep on one envelope.
    """
    if len(models) != len(forces):
        raise ValueError(f"{len(models)} models but {len(forces)} force functions")
    t = time_grid(duration, fs)
    out: list[Response] = []
    keys = [_force_key(f) for f in forces]
    bases = [_modal_basis(m) for m in models]
    i, last_key, U3, work = 0, None, None, {}
    while i < len(models):
        j = i + 1
        nd = models[i].dofs
        while (j < len(models) and j - i < _GROUP and keys[j] == keys[i]
               and bases[j][0].size == bases[i][0].size and models[j].dofs == nd):
            j += 1
        if (keys[i], nd) != last_key:
            last_key, U3 = (keys[i], nd), _forcing_samples(forces[i], t.size, 1.0 / fs, nd)
        out += _exact_group(models[i:j], U3, t, outputs, [np.zeros(2 * nd)] * (j - i), work, bases[i:j])
        i = j
    return out


def _force_key(force: ForceFn):
    try:
        return hash(getattr(force, "__self__", force)), getattr(force, "__name__", "")
    except TypeError:
        return id(force)


# --- fixed-step RK4 ---------------------------------------------------------------

@dataclass(frozen=True)
class _Batch:
    M_inv: np.ndarray      # (B, 4, 4)
    K: np.ndarray          # (B, 4, 4)
    C: np.ndarray          # (B, 4, 4)
    r: np.ndarray          # (B, 4, 3)  corner positions
    k: np.ndarray          # (B, 4, 2)  (kx, kz) per corner
    c: np.ndarray          # (B, 4, 2)
    Qg: np.ndarray         # (B, 4)
    J8: np.ndarray         # (B, 8, 4)


def _batch(params: Sequence[ScreenParams]) -> _Batch:
    models = [linear_model(p) for p in params]
    return _Batch(
        M_inv=np.stack([np.linalg.inv(m.M) for m in models]),
        K=np.stack([m.K for m in models]),
        C=np.stack([m.C for m in models]),
        r=np.stack([corner_positions(p) for p in params]),
        k=np.stack([np.stack([p.isolators.kx, p.isolators.kz], -1) for p in params]),
        c=np.stack([p.zeta * np.stack([p.isolators.cx, p.isolators.cz], -1) for p in params]),
        Qg=np.stack([gravity_force(p) for p in params]),
        J8=np.stack([m.J for m in models]),
    )


def _nonlinear_spring_force(b: _Batch, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """Generalised isolator force of the large-angle model, shape (B, 4)."""
    u, J = corner_motion_nonlinear(b.r, q)
    ud = np.einsum("bcdj,bj->bcd", J, qd)
    f = -b.k * u - b.c * ud
    return np.einsum("bcdj,bcd->bj", J, f)


def _nonlinear_static(b: _Batch, i: int, guess: np.ndarray) -> np.ndarray:
    def residual(q):
        u, J = corner_motion_nonlinear(b.r[i], q[None])
        return np.einsum("cdj,cd->j", J[0], -b.k[i] * u[0]) + b.Qg[i]
    sol = scipy.optimize.root(residual, guess, tol=1e-12)
    if not sol.success:
        raise RuntimeError(f"large-angle static equilibrium did not converge: {sol.message}")
    return sol.x


def rk4_step(accel, q: np.ndarray, qd: np.ndarray, a0: np.ndarray, um: np.ndarray, u1: np.ndarray,
             h: float) -> tuple[np.ndarray, np.ndarray]:
    """One classical RK4 step of ``q'' = accel(q, q', u)``.

    ``a0`` is ``accel`` at the step's start (callers sample it for output anyway); ``um`` and
    ``u1`` are the force at the midpoint and the end.  Returns ``(q, q')`` after the step.
    """
    k1x, k1v = qd, a0
    k2x = qd + 0.5 * h * k1v
    k2v = accel(q + 0.5 * h * k1x, k2x, um)
    k3x = qd + 0.5 * h * k2v
    k3v = accel(q + 0.5 * h * k2x, k3x, um)
    k4x = qd + h * k3v
    k4v = accel(q + h * k3x, k4x, u1)
    return q + (h / 6.0) * (k1x + 2 * k2x + 2 * k3x + k4x), qd + (h / 6.0) * (k1v + 2 * k2v + 2 * k3v + k4v)


def simulate_rk4(params: Sequence[ScreenParams], forces: Sequence[ForceFn], duration: float, *,
                 h: float = 1.0 / 1200.0, fs: float = 1200.0, nonlinear: bool = False,
                 q0: np.ndarray | None = None, qd0: np.ndarray | None = None) -> list[Response]:
    """Fixed-step RK4 (thesis 2.3.3) for a batch of parameter sets.

    Parameters
    ----------
    params : sequence of ScreenParams, length B
    forces : sequence of callables, length B
        ``force(t) -> (len(t), 4)`` generalised excitation of each run.
    duration : float
        Record length, s.
    h : float
        Integration step, s; the output rate ``fs`` must be ``1/(n h)`` for integer n.
    nonlinear : bool
        Large-angle kinematics (Eq. 10-21) instead of the small-angle model.
    q0, qd0 : ndarray, shape (B, 4) or (4,), optional
        Initial state (from the unloaded position); default: static equilibrium at rest.

    Returns
    -------
    list of Response
    """
    if len(params) != len(forces):
        raise ValueError(f"{len(params)} parameter sets but {len(forces)} force functions")
    sub = 1.0 / (fs * h)
    n_sub = int(round(sub))
    if n_sub < 1 or abs(sub - n_sub) > 1e-6:
        raise ValueError(f"output rate {fs} Hz is not an integer fraction of 1/h = {1 / h:g} Hz")
    t_out = time_grid(duration, fs)
    n_steps = (t_out.size - 1) * n_sub
    b = _batch(params)
    B = len(params)
    # Forcing at every step start and midpoint, computed once (vectorised in time).
    t_half = np.arange(2 * n_steps + 1) * (h / 2.0)
    U = np.stack([np.asarray(f(t_half), dtype=float) for f in forces])     # (B, 2N+1, 4)

    if nonlinear:
        q_eq = np.stack([_nonlinear_static(b, i, np.linalg.solve(b.K[i], b.Qg[i])) for i in range(B)])
    else:
        q_eq = np.stack([np.linalg.solve(b.K[i], b.Qg[i]) for i in range(B)])
    q = q_eq.copy() if q0 is None else np.broadcast_to(np.asarray(q0, float), (B, 4)).copy()
    qd = np.zeros((B, 4)) if qd0 is None else np.broadcast_to(np.asarray(qd0, float), (B, 4)).copy()

    def accel(q, qd, u):
        if nonlinear:
            Q = _nonlinear_spring_force(b, q, qd) + b.Qg + u
        else:
            Q = b.Qg + u - np.einsum("bij,bj->bi", b.K, q) - np.einsum("bij,bj->bi", b.C, qd)
        return np.einsum("bij,bj->bi", b.M_inv, Q)

    n_out = t_out.size
    Q_out = np.empty((B, n_out, 4))
    QD_out = np.empty((B, n_out, 4))
    QDD_out = np.empty((B, n_out, 4))
    Q_out[:, 0], QD_out[:, 0] = q, qd
    QDD_out[:, 0] = accel(q, qd, U[:, 0])
    for k in range(n_steps):
        u0, um, u1 = U[:, 2 * k], U[:, 2 * k + 1], U[:, 2 * k + 2]
        q, qd = rk4_step(accel, q, qd, accel(q, qd, u0), um, u1, h)
        if (k + 1) % n_sub == 0:
            j = (k + 1) // n_sub
            Q_out[:, j], QD_out[:, j] = q, qd
            QDD_out[:, j] = accel(q, qd, u1)

    out = []
    for i in range(B):
        if nonlinear:
            disp, vel, acc = _nonlinear_corners(b.r[i], Q_out[i], QD_out[i], QDD_out[i])
        else:
            J = b.J8[i]
            disp, vel, acc = Q_out[i] @ J.T, QD_out[i] @ J.T, QDD_out[i] @ J.T
        out.append(Response(t=t_out, q=Q_out[i], qd=QD_out[i], qdd=QDD_out[i], disp=disp, vel=vel, acc=acc))
    return out


def _nonlinear_corners(r: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray):
    """Corner motions of the large-angle model, each (n, 8) in SENSOR_CHANNELS order."""
    u, J = corner_motion_nonlinear(r, q)
    vel = np.einsum("ncdj,nj->ncd", J, qd)
    # d/dt J along the trajectory, by a central difference in q along q' (exact to O(eps^2)).
    eps = 1e-4
    _, Jp = corner_motion_nonlinear(r, q + eps * qd)
    _, Jm = corner_motion_nonlinear(r, q - eps * qd)
    acc = np.einsum("ncdj,nj->ncd", J, qdd) + np.einsum("ncdj,nj->ncd", (Jp - Jm) / (2 * eps), qd)

    def channels(a):   # (n, 4, 2[x, z]) -> (n, 8) as F1R_z, F1R_x, ...
        return a[..., ::-1].reshape(a.shape[0], 8)

    return channels(u), channels(vel), channels(acc)
