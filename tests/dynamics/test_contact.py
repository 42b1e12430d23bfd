"""Compression-only isolators (``pipeline.dynamics.contact``): the linear model while every
corner is loaded, free flight once the mounts would have to pull."""

from dataclasses import replace

import numpy as np
import pytest

from pipeline.config import compose, to_dict
from pipeline.dynamics.config import excitation_from_cfg, screen_from_cfg
from pipeline.dynamics.contact import corner_arrays, simulate_contact
from pipeline.dynamics.engines import simulate_exact
from pipeline.dynamics.matrices import linear_model


def _load(option: str):
    c = to_dict(compose([f"screen={option}"]))
    return screen_from_cfg(c), excitation_from_cfg(c)


@pytest.fixture(scope="module")
def rubber6():
    return _load("calibrated6/config9_cold")


def _support_force(model, resp) -> np.ndarray:
    """Vertical force of each isolator on the screen by the linear law, N, shape (n, 4)."""
    Jc, kc, cc = corner_arrays(model)
    uz = resp.q @ Jc[:, 2, :].T
    vz = resp.qd @ Jc[:, 2, :].T
    return -(kc[:, 2] * uz + cc[:, 2] * vz)


@pytest.mark.parametrize("dofs", [4, 6])
def test_loaded_corners_follow_the_linear_model(rubber6, dofs):
    """At 20 % of the working moment no corner unloads: RK4 at 1200 Hz is the exact engine."""
    p, ex = rubber6
    ex = replace(ex, exciter=replace(ex.exciter, weight_setting=0.2), envelope=replace(ex.envelope, duration=40.0),
                 dofs=dofs)
    m = linear_model(p, dofs)
    ref = simulate_exact(m, ex.force, 40.0, 1200.0)
    got, lifted = simulate_contact(m, ex.force, 40.0, 1200.0)
    assert not lifted.any()
    assert _support_force(m, got).min() > 0
    scale = np.abs(ref.acc).max()
    np.testing.assert_allclose(got.acc, ref.acc, atol=2e-6 * scale)
    np.testing.assert_allclose(got.disp, ref.disp, atol=2e-6 * np.abs(ref.disp).max())


def test_a_screen_above_its_mounts_falls_freely_until_it_lands(rubber6):
    """Raised 10 mm above the unloaded mounts and let go: z = z0 - g t^2 / 2, no rotation,
    until the corners touch at t = sqrt(2 z0 / g) = 45.2 ms; then the mounts push back."""
    p, ex = rubber6
    m = linear_model(p, 6)
    q0 = np.zeros(6)
    q0[2] = 0.010
    resp, lifted = simulate_contact(m, lambda t: np.zeros((t.size, 6)), 0.2, 1200.0, q0=q0)
    t_land = np.sqrt(2 * 0.010 / p.g)
    flying = resp.t < t_land - 1e-3
    assert lifted[flying].all()
    np.testing.assert_allclose(resp.q[flying, 2], 0.010 - 0.5 * p.g * resp.t[flying] ** 2, rtol=0, atol=1e-12)
    np.testing.assert_allclose(resp.qdd[flying], np.r_[0, 0, -p.g, 0, 0, 0][None, :].repeat(flying.sum(), 0),
                               atol=1e-12)
    assert not lifted[resp.t > t_land + 5e-3].all()          # landed
    assert resp.q[:, 2].min() < 0                            # and compressed the mounts


def test_the_full_run_lifts_the_rubber_screen_but_no_mount_pulls(rubber6):
    """The default start-run-stop of the calibrated rubber screen: the linear model pulls on
    its mounts through the resonances; with contact no loaded corner pulls, and the corners
    fly for part of the run-down."""
    p, ex = rubber6
    ex = replace(ex, dofs=6)
    m = linear_model(p, 6)
    T = ex.envelope.duration
    lin = simulate_exact(m, ex.force, T, 600.0)
    assert _support_force(m, lin).min() < -1e3                # the linear model pulls by over 1 kN
    got, lifted = simulate_contact(m, ex.force, T, 600.0)
    f = _support_force(m, got)
    assert f[~lifted].min() >= -1e-6 * np.abs(f).max()
    stop = got.t > ex.envelope.t_coast
    assert lifted[stop].any(axis=0).all()                     # every corner leaves its mount in the stop
    steady = (got.t > ex.envelope.t_steady + 10) & (got.t < ex.envelope.t_coast)
    assert not lifted[steady].any()                           # but not at the operating speed


def test_only_the_named_kinds_lift(rubber6):
    """``kinds`` names the isolator kinds that cannot pull: a rubber screen with only
    ``resatec`` named keeps the linear law on every corner."""
    p, ex = rubber6
    ex = replace(ex, envelope=replace(ex.envelope, duration=50.0), dofs=6)
    m = linear_model(p, 6)
    ref = simulate_exact(m, ex.force, 50.0, 600.0)
    got, lifted = simulate_contact(m, ex.force, 50.0, 600.0, kinds=["resatec"])
    assert not lifted.any()
    np.testing.assert_allclose(got.acc, ref.acc, atol=1e-5 * np.abs(ref.acc).max())
    assert simulate_contact(m, ex.force, 50.0, 600.0, kinds=["rubber"])[1].any()


def test_contact_refuses_a_force_of_the_wrong_shape(rubber6):
    p, _ = rubber6
    with pytest.raises(ValueError, match=r"force\(t\) must return shape \(len\(t\), 6\) for the 6-DOF model"):
        simulate_contact(linear_model(p, 6), lambda t: np.zeros((t.size, 4)), 1.0, 100.0)


@pytest.mark.parametrize("run_id", ["training-000016", "training-000025"])
def test_a_run_down_with_lift_off_stays_bounded(run_id):
    """Two rubber runs of the default draw (healthy; F2L faulty) flew off in the run-down while
    a lifted corner dropped its shear springs: re-engaged from the unloaded position after a
    lateral drift in flight, each landing put 0.5 k u^2 into the screen (2e5 m/s^2, corners
    'lifted' for 25-29 s, the screen ending metres up).  Kept engaged, the run stays within
    the operating level, lifts for seconds, and ends where it started."""
    from pipeline.scenarios.realise import SimContext, realise
    from pipeline.presets import load_presets
    from pipeline.stages.simulate_dataset import build_specs

    c = to_dict(compose([]))
    spec = {s.run_id: s for s in build_specs(c["scenarios"])}[run_id]
    ctx = SimContext(base={k: c[k] for k in ("screen", "exciter", "envelope", "sim")},
                     presets=load_presets([spec.preset]), scenarios=c["scenarios"])
    p, ex = realise(spec, ctx)
    m = linear_model(p, ex.dofs)
    resp, lifted = simulate_contact(m, ex.force, ex.envelope.duration, 1200.0, outputs=("acc", "disp"),
                                    kinds=spec.lift_off.split(","))
    steady = (resp.t > ex.envelope.t_steady + 10) & (resp.t < ex.envelope.t_coast)
    assert np.abs(resp.acc).max() < 1.5 * np.abs(resp.acc[steady]).max()
    assert 0.5 < lifted.sum(axis=0).max() / 1200.0 < 8.0          # it does lift, for seconds, not a flight
    np.testing.assert_allclose(resp.q[-1], m.q_static, atol=0.01)
