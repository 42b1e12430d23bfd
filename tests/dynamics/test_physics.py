"""Physics invariants of the 4-DOF model, with answers known by hand."""

from dataclasses import replace

import numpy as np
import pytest

from pipeline.dynamics import (Envelope, Excitation, Isolators, ScreenParams, SideMotors, linear_model,
                               modal_analysis, simulate_exact)
from pipeline.dynamics.exciters import Drive
from pipeline.names import CORNERS


def test_stiffness_and_damping_symmetric_positive_definite(presets):
    for name, p in presets.items():
        m = linear_model(p)
        for mat in (m.K, m.C):
            assert np.allclose(mat, mat.T, rtol=0, atol=1e-9 * np.abs(mat).max()), name
            assert np.linalg.eigvalsh(mat).min() > 0, name
        assert np.allclose(m.M, np.diag(np.diag(m.M)))


def test_static_deflection_is_load_share_over_corner_stiffness(test_screen):
    p, _ = test_screen
    m = linear_model(p)
    W = p.mass * p.g
    # L/R symmetric stiffness: each F2 corner carries W b / (a + b) / 2, each F1 corner W a / (a + b) / 2.
    expect_F2 = W * p.b / (p.a + p.b) / 2 / p.isolators.kz[CORNERS.index("F2R")]
    expect_F1 = W * p.a / (p.a + p.b) / 2 / p.isolators.kz[CORNERS.index("F1R")]
    d = m.static_deflection
    assert d["F2R"] == pytest.approx(expect_F2, rel=1e-10)
    assert d["F2L"] == pytest.approx(expect_F2, rel=1e-10)
    assert d["F1R"] == pytest.approx(expect_F1, rel=1e-10)
    assert d["F1L"] == pytest.approx(expect_F1, rel=1e-10)
    # The rubber preset sits at ~16 mm at the discharge end: Table 6 configs 8/9 measured 15-17 mm.
    assert 0.015 < d["F2R"] < 0.017


def test_decoupled_bounce_frequency():
    iso = Isolators(kz=2.0e5, kx=1.0e5, cz=0.0, cx=0.0)
    # CG centred over the isolators and at their height: z bounce decouples from pitch and x.
    p = ScreenParams(mass=1500.0, Jy=1200.0, Jx=500.0, a=1.5, b=1.5, c=0.0, w=1.2, isolators=iso)
    modes = {m.dof: m for m in modal_analysis(p)}
    assert modes["z"].freq_hz == pytest.approx(np.sqrt(4 * 2.0e5 / 1500.0) / (2 * np.pi), rel=1e-12)
    assert modes["x"].freq_hz == pytest.approx(np.sqrt(4 * 1.0e5 / 1500.0) / (2 * np.pi), rel=1e-12)
    assert modes["roll"].freq_hz == pytest.approx(np.sqrt(4 * 2.0e5 * 0.6**2 / 500.0) / (2 * np.pi), rel=1e-12)
    assert modes["pitch"].freq_hz == pytest.approx(np.sqrt(4 * 2.0e5 * 1.5**2 / 1200.0) / (2 * np.pi), rel=1e-12)
    assert all(m.damping_ratio == pytest.approx(0.0, abs=1e-12) for m in modes.values())


def test_symmetric_screen_with_symmetric_forcing_does_not_roll(test_screen):
    p, ex = test_screen
    short = replace(ex, envelope=Envelope(rpm_op=960, t_stat=0.5, t_up=2, t_down=3, duration=8))
    r = simulate_exact(linear_model(p), short.force, 8.0)
    assert np.abs(r.q[:, 3]).max() < 1e-12
    assert np.abs(r.q[:, 1] - r.q[0, 1]).max() > 1e-3          # but it does bounce


def test_unsynchronised_side_motors_excite_roll(test_screen):
    p, ex = test_screen
    env = Envelope(rpm_op=960, t_stat=0.5, t_up=2, t_down=3, duration=8)
    mismatched = Excitation(ex.exciter, env, drives=(Drive(1.0), Drive(1.0, phase_deg=30.0)))
    r = simulate_exact(linear_model(p), mismatched.force, 8.0)
    assert np.abs(r.q[:, 3]).max() > 1e-4                     # rad


def test_free_decay_loses_energy(test_screen):
    p, _ = test_screen
    m = linear_model(p)
    q0 = m.q_static + np.array([0.004, 0.003, 0.002, 0.001])
    r = simulate_exact(m, lambda t: np.zeros((len(t), 4)), 6.0, q0=q0)
    dq = r.q - m.q_static
    E = 0.5 * np.einsum("ni,ij,nj->n", r.qd, m.M, r.qd) + 0.5 * np.einsum("ni,ij,nj->n", dq, m.K, dq)
    assert np.all(np.diff(E) <= 1e-12 * E[0])
    assert E[-1] < 0.01 * E[0]


def test_softening_one_corner_lowers_frequencies_and_sags_that_corner(test_screen):
    p, _ = test_screen
    soft = p.with_isolators(p.isolators.scaled(kz={"F2R": 0.78}, kx={"F2R": 0.78}))
    f0 = [m.freq_hz for m in modal_analysis(p)]
    f1 = [m.freq_hz for m in modal_analysis(soft)]
    assert all(b <= a + 1e-12 for a, b in zip(f0, f1))
    assert sum(f1) < sum(f0)
    d0, d1 = linear_model(p).static_deflection, linear_model(soft).static_deflection
    assert d1["F2R"] > d0["F2R"] * 1.05
    assert d1["F2R"] == max(d1.values())


def test_catalogue_force_amplitude():
    # Appendix A: 45.78 kN at 960 rpm for a working moment of 906 kg cm, per motor.
    motors = SideMotors(working_moment=9.06, alpha_deg=50.0, e=0.614, f=0.527)
    env = Envelope(rpm_op=960, t_stat=0.0, t_up=1.0, t_down=1.0, duration=4.0)
    ex = Excitation(motors, env, drives=(Drive(), Drive()))
    t = np.linspace(1.5, 2.5, 20001)
    Q = ex.force(t)
    resultant = np.hypot(Q[:, 0], Q[:, 1])
    assert resultant.max() == pytest.approx(2 * 45780.0, rel=2e-3)
    # The resultant acts along the 50 degree drive line.
    i = np.argmax(resultant)
    assert np.degrees(np.arctan2(Q[i, 1], Q[i, 0])) % 180 == pytest.approx(50.0, abs=1e-6)


def test_stroke_against_eq2_and_measured(test_screen):
    p, ex = test_screen
    # Section 3.3: 8-9 mm stroke at 90 % weight setting.
    ex90 = replace(ex, exciter=replace(ex.exciter, weight_setting=0.9),
                   envelope=Envelope(rpm_op=960, t_stat=0.5, t_up=2, t_down=2, duration=12))
    r = simulate_exact(linear_model(p), ex90.force, 12.0)
    steady = (r.t > 8.0) & (r.t < 9.5)
    alpha = np.deg2rad(50.0)
    along = r.q[steady, 0] * np.cos(alpha) + r.q[steady, 1] * np.sin(alpha)
    stroke = np.ptp(along)
    eq2 = 2 * (0.9 * 9.06 / 2) / p.mass * 2          # 2 x static moment x N / m_screen, m
    # Above resonance the stroke approaches Eq. 2 from above (dynamic amplification).
    assert eq2 < stroke < 1.10 * eq2
    assert abs(stroke - 0.0085) / 0.0085 < 0.25     # measured 8-9 mm; model is ~19 % high
