"""The engines agree with each other and with the envelope's closed forms."""

from dataclasses import replace

import numpy as np
import pytest

from pipeline.dynamics import engines
from pipeline.dynamics import (Envelope, linear_model, linear_recurrence, simulate_exact, simulate_exact_batch,
                               simulate_rk4)

SHORT = Envelope(rpm_op=960, t_stat=0.5, t_up=2.0, t_down=4.0, duration=10.0)


@pytest.fixture(scope="module")
def short(test_screen):
    p, ex = test_screen
    return p, replace(ex, envelope=SHORT)


def test_exact_engine_matches_fine_step_rk4(short):
    p, ex = short
    exact = simulate_exact(linear_model(p), ex.force, SHORT.duration, 1200.0)
    rk = simulate_rk4([p], [ex.force], SHORT.duration, h=1 / 4800, fs=1200.0)[0]
    dyn = exact.disp - exact.disp[0]
    assert np.abs(rk.disp - exact.disp).max() < 1e-6 * np.abs(dyn).max()
    assert np.abs(rk.acc - exact.acc).max() < 1e-5 * np.abs(exact.acc).max()


def test_nonlinear_matches_linear_at_small_amplitude(short):
    p, ex = short
    small = replace(ex, exciter=replace(ex.exciter, weight_setting=0.02))
    lin = simulate_rk4([p], [small.force], 4.0, nonlinear=False)[0]
    nl = simulate_rk4([p], [small.force], 4.0, nonlinear=True)[0]
    dyn = np.abs(lin.disp - lin.disp[0]).max()
    assert dyn > 1e-5
    # Gravity preload is the same to first order; the motion about it agrees to < 1 %.
    assert np.abs((nl.disp - nl.disp[0]) - (lin.disp - lin.disp[0])).max() < 0.01 * dyn
    assert np.abs(nl.disp[0] - lin.disp[0]).max() < 1e-3 * np.abs(lin.disp[0]).max()


def test_batch_equals_single_runs(short, monkeypatch):
    p, ex = short
    # Groups of 2 over 5 runs: the scratch buffers are reused across groups and the last
    # group is shorter, the cases a buffer mix-up would show in.
    monkeypatch.setattr(engines, "_GROUP", 2)
    soft = [p.with_isolators(p.isolators.scaled(kz={"F1L": f})) for f in (1.0, 0.8, 0.9, 1.1, 0.7)]
    models = [linear_model(s) for s in soft]
    batch = simulate_exact_batch(models, [ex.force] * 5, 5.0, outputs=("acc",))
    for m, r in zip(models, batch):
        single = simulate_exact(m, ex.force, 5.0)
        assert r.disp is None and r.qdd is None
        assert np.abs(single.acc - r.acc).max() < 1e-12 * np.abs(single.acc).max()
        np.testing.assert_allclose(single.acc, single.qdd @ m.J.T, rtol=0, atol=1e-12 * np.abs(single.acc).max())
    assert not np.allclose(batch[0].acc, batch[1].acc)


def test_rk4_batch_vectorised(short):
    p, ex = short
    soft = p.with_isolators(p.isolators.scaled(kz={"F1L": 0.8}))
    both = simulate_rk4([p, soft], [ex.force, ex.force], 2.0)
    one = simulate_rk4([soft], [ex.force], 2.0)[0]
    assert np.allclose(both[1].disp, one.disp, rtol=0, atol=1e-15)


def test_linear_recurrence_matches_direct_loop():
    rng = np.random.default_rng(0)
    a = np.array([0.999 * np.exp(0.05j), 0.9 * np.exp(1.0j), 0.5 + 0j])
    r = rng.normal(size=(3, 3000)) + 1j * rng.normal(size=(3, 3000))
    y0 = np.array([1.0 + 2j, -1j, 0.3])
    y = linear_recurrence(a, r, y0)
    ref = np.empty_like(y)
    ref[:, 0] = y0
    for k in range(r.shape[1]):
        ref[:, k + 1] = a * ref[:, k] + r[:, k]
    assert np.abs(y - ref).max() < 1e-10


def test_phase_is_integral_of_speed():
    env = Envelope(rpm_op=960, t_stat=1, t_up=4, t_down=10, duration=20, coastdown="exponential", rpm_end=30)
    t = np.linspace(0, 20, 200001)
    w = env.omega(t)
    num = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])
    # (trapezoid error at the final 30 rpm -> 0 step is w dt / 2 = 1.6e-4 rad)
    assert np.abs(env.phase(t) - num).max() < 2e-4
    ramp = (t > 1.5) & (t < 5)
    # omega * t would sweep the phase far too fast during the ramp.
    assert np.abs(w[ramp] * t[ramp] - env.phase(t[ramp])).min() > 1.0
    # Exponential coast-down reaches rpm_end after t_down.
    assert env.rpm(np.array([env.t_rest - 1e-9]))[0] == pytest.approx(30.0, rel=1e-6)


def test_linear_coastdown_speed():
    env = Envelope(rpm_op=960, t_stat=5, t_up=4, t_down=30, duration=110)
    assert env.rpm(np.array([env.t_coast + 15.0]))[0] == pytest.approx(480.0)
    assert env.rpm(np.array([7.0]))[0] == pytest.approx(480.0)
    assert env.rpm(np.array([2.0, 107.0])).tolist() == [0.0, 0.0]
