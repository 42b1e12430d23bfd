"""Engine benchmark on the test-screen envelope (Appendix I, Table 22: 110 s, 1200 Hz output).

Times, in one run and on one core: the exact engine, the vectorised RK4 engine, a
plain-Python RK4 loop as the thesis describes (a step function called per step on small
numpy arrays), and scipy.integrate.solve_ivp (RK45, rtol=1e-8); then a batch of 100
envelopes with different stiffness on the exact engine.
"""

from __future__ import annotations

import math
import platform
import time

import numpy as np
import scipy.integrate
from threadpoolctl import threadpool_limits

from pipeline.config import compose, to_dict
from pipeline.dynamics import linear_model, simulate_exact, simulate_exact_batch, simulate_rk4
from pipeline.dynamics.config import excitation_from_cfg, screen_from_cfg


def _plain_python_rk4(model, excitation, duration: float, h: float) -> np.ndarray:
    """The thesis's way: a Python loop over steps calling G(y, t) (Section 2.3.3)."""
    env, ex = excitation.envelope, excitation.exciter
    Minv = np.linalg.inv(model.M)
    K, C = model.K, model.C
    S = ex.weight_setting * ex.working_moment / 2.0
    w_op = env.rpm_op * 2 * math.pi / 60.0
    # generalised-force directions of each motor's in-plane and lateral components
    from pipeline.dynamics.kinematics import generalized_force
    a = math.radians(ex.alpha_deg)
    g_drive = [generalized_force(np.array([ex.f, gj, ex.e]), np.array([math.cos(a), 0.0, math.sin(a)])) for gj in ex.g]
    g_lat = [generalized_force(np.array([ex.f, gj, ex.e]), np.array([0.0, 1.0, 0.0])) for gj in ex.g]

    def speed(t):
        if t < env.t_start:
            return 0.0, 0.0
        if t < env.t_steady:
            s = t - env.t_start
            return w_op * s / env.t_up, w_op * s * s / (2 * env.t_up)
        phi_up = w_op * env.t_up / 2
        if t < env.t_coast:
            return w_op, phi_up + w_op * (t - env.t_steady)
        phi_st = phi_up + w_op * (env.t_coast - env.t_steady)
        if t < env.t_rest:
            s = t - env.t_coast
            return w_op * (1 - s / env.t_down), phi_st + w_op * (s - s * s / (2 * env.t_down))
        return 0.0, phi_st + w_op * env.t_down / 2

    def G(y, t):
        w, ph = speed(t)
        F = np.zeros(4)
        amp = S * w * w
        for j, sign in enumerate((1.0, -1.0)):
            F += amp * math.sin(ph) * g_drive[j] + sign * amp * math.cos(ph) * g_lat[j]
        q, qd = y[:4], y[4:]
        return np.concatenate([qd, Minv @ (F - K @ q - C @ qd)])

    n = int(round(duration / h)) + 1
    y = np.zeros(8)
    out = np.empty((n, 4))
    out[0] = y[:4]
    t = 0.0
    for k in range(1, n):
        k1 = G(y, t)
        k2 = G(y + 0.5 * h * k1, t + 0.5 * h)
        k3 = G(y + 0.5 * h * k2, t + 0.5 * h)
        k4 = G(y + h * k3, t + h)
        y = y + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
        t = k * h
        out[k] = y[:4]
    return out + model.q_static, G


def _timed(fn, repeat: int = 1):
    best, result = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t0)
    return best, result


def run() -> dict:
    cfg = to_dict(compose([]))
    params, excitation = screen_from_cfg(cfg), excitation_from_cfg(cfg)
    model = linear_model(params)
    T = excitation.envelope.duration
    fs = 1200.0
    J = model.J
    with threadpool_limits(1):
        # Displacement is what the engines are compared on; acceleration comes at no extra cost.
        t_fast, fast = _timed(lambda: simulate_exact(model, excitation.force, T, fs, outputs=("disp", "acc")), repeat=5)
        t_rk4, rk4 = _timed(lambda: simulate_rk4([params], [excitation.force], T, h=1 / fs, fs=fs)[0])
        t_plain, (plain_q, G) = _timed(lambda: _plain_python_rk4(model, excitation, T, 1 / fs))
        t_eval = fast.t

        def ivp():
            sol = scipy.integrate.solve_ivp(lambda t, y: G(y, t), (0.0, T), np.zeros(8), method="RK45",
                                            rtol=1e-8, atol=1e-12, t_eval=t_eval)
            return sol.y[:4].T + model.q_static, sol.nfev
        t_ivp, (ivp_q, nfev) = _timed(ivp)

        rng = np.random.default_rng(0)
        batch_params = [params.with_isolators(params.isolators.scaled(kz=rng.uniform(0.75, 1.25, 4)))
                        for _ in range(100)]
        models = [linear_model(p) for p in batch_params]
        # A dataset sweep keeps the 8 accelerometer channels (what the features read).
        t_batch, _ = _timed(lambda: simulate_exact_batch(models, [excitation.force] * 100, T, fs, outputs=("acc",)), repeat=2)

    peak = float(np.abs(fast.disp).max())

    def dev(q):
        return float(np.abs(q @ J.T - fast.disp).max() / peak)

    result = {
        "envelope": {"duration_s": T, "fs_hz": fs, "rpm_op": excitation.envelope.rpm_op, "screen": params.name,
                     "isolator": params.isolators.name},
        "seconds": {"exact": t_fast, "rk4_vectorised": t_rk4, "plain_python_rk4": t_plain,
                    "solve_ivp_rk45_rtol1e-8": t_ivp, "exact_batch_100": t_batch},
        "speedup_vs_plain_loop": {"exact": t_plain / t_fast, "rk4_vectorised": t_plain / t_rk4,
                                  "solve_ivp_rk45_rtol1e-8": t_plain / t_ivp},
        "exact_vs_solve_ivp": t_ivp / t_fast,
        "max_displacement_deviation_rel_peak": {"rk4_vectorised": dev(rk4.q), "plain_python_rk4": dev(plain_q),
                                                "solve_ivp_rk45_rtol1e-8": dev(ivp_q)},
        "peak_displacement_m": peak,
        "solve_ivp_nfev": int(nfev),
        "goals": {"exact_200x_plain": t_plain / t_fast >= 200, "exact_100x_solve_ivp": t_ivp / t_fast >= 100,
                  "deviation_below_1e-4": max(dev(rk4.q), dev(plain_q), dev(ivp_q)) < 1e-4,
                  "batch_100_under_2s": t_batch < 2.0},
        "machine": {"python": platform.python_version(), "processor": platform.processor() or platform.machine(),
                    "threads": 1},
    }
    print(f"test-screen envelope, {T:.0f} s at {fs:.0f} Hz, one core")
    for k, v in result["seconds"].items():
        ratio = t_plain / v
        print(f"  {k:<26} {v:9.3f} s   x{ratio:8.1f} vs plain loop")
    print(f"  exact engine vs solve_ivp: x{t_ivp / t_fast:.0f}")
    for k, v in result["max_displacement_deviation_rel_peak"].items():
        print(f"  deviation {k:<26} {v:.2e} of peak")
    return result
