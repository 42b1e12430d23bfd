"""The 6-DOF linear training model (``sim.dofs=6``): lateral bounce and yaw beside the
thesis's (x, z, pitch, roll), through the same exact engine."""

from dataclasses import replace

import numpy as np
import pytest

from pipeline.config import compose, to_dict
from pipeline.dynamics.config import excitation_from_cfg, isolators_from_cfg, screen_from_cfg
from pipeline.dynamics.engines import simulate_exact
from pipeline.dynamics.exciters import Drive
from pipeline.dynamics.kinematics import corner_positions
from pipeline.dynamics.matrices import linear_model
from pipeline.dynamics.rigid6 import DOF4_IN_6, DOFS6, modal_analysis6
from pipeline.dynamics.simulate import simulate_response

SIX_DOF_PRESETS = ("config2_cold", "config5_cold", "config9_cold")


def _load(option: str):
    c = to_dict(compose([f"screen={option}"]))
    return screen_from_cfg(c), excitation_from_cfg(c)


def _freqs(model) -> np.ndarray:
    lam = np.linalg.eigvals(model.state_matrix)
    return np.sort(np.abs(lam[lam.imag > 0]) / (2 * np.pi))


@pytest.fixture(scope="module")
def rubber6():
    return _load("calibrated6/config9_cold")


def test_six_dof_block_is_the_four_dof_model_plus_the_shear_on_roll(rubber6):
    """Lateral shear under the CG resists roll (``ky c^2``): that is the only term the
    4-DOF model's (x, z, pitch, roll) block lacks."""
    p, _ = rubber6
    m4, m6 = linear_model(p), linear_model(p, dofs=6)
    r = corner_positions(p)
    extra = np.zeros((4, 4))
    extra[3, 3] = float(np.sum(p.isolators.ky * r[:, 2] ** 2))
    block = np.ix_(DOF4_IN_6, DOF4_IN_6)
    np.testing.assert_allclose(m6.K[block], m4.K + extra, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(m6.M[block], m4.M)
    assert m6.J.shape == (8, 6) and m6.K.shape == (6, 6)


def test_gravity_compresses_the_corners_as_in_the_four_dof_model(rubber6):
    p, _ = rubber6
    d4, d6 = linear_model(p).static_deflection, linear_model(p, dofs=6).static_deflection
    assert d6 == pytest.approx(d4, rel=1e-9)


def test_modes_match_the_rigid_body_modal_analysis(rubber6):
    """A consistency check, not a known answer: the time-domain model and modal_analysis6 build K
    from the same corner matrix, so this pins their assembly (mass, inertias, damping) against each
    other; the matrix itself is pinned by the closed forms in test_rigid6."""
    p, _ = rubber6
    iso = p.isolators
    modes = modal_analysis6(p.mass, p.Jy, p.Jx, p.Jz, corner_positions(p), (iso.kx, iso.ky, iso.kz),
                            (p.zeta * iso.cx, p.zeta * iso.cy, p.zeta * iso.cz))
    np.testing.assert_allclose(_freqs(linear_model(p, dofs=6)), sorted(m.freq_hz for m in modes), rtol=1e-9)


def test_modal_analysis_of_the_six_dof_model_is_the_rigid_body_one(rubber6):
    """``modal_analysis(p, dofs=6)`` (what a simulated hammer test of a ``sim.dofs=6`` run sees)
    gives modal_analysis6's frequencies and dominant DOFs; the default stays the 4-DOF model."""
    from pipeline.dynamics.modal import modal_analysis

    p, _ = rubber6
    iso = p.isolators
    ref = modal_analysis6(p.mass, p.Jy, p.Jx, p.Jz, corner_positions(p), (iso.kx, iso.ky, iso.kz),
                          (p.zeta * iso.cx, p.zeta * iso.cy, p.zeta * iso.cz))
    got = modal_analysis(p, dofs=6)
    np.testing.assert_allclose([m.freq_hz for m in got], [m.freq_hz for m in ref], rtol=1e-9)
    assert [m.dof for m in got] == [m.dof for m in ref] and len({m.dof for m in got} & {"y", "yaw"}) == 2
    assert sorted(m.dof for m in modal_analysis(p)) == ["pitch", "roll", "x", "z"]


def test_hammer_point_is_a_body_point_and_a_corner_by_default(rubber6):
    """``impulse_response(point=...)`` hits a body point given from the CG, as the campaign's
    hammer record does: at a mount's position it is that corner's blow, and elsewhere the
    pitch moment follows ``r × F`` (a blow forward of the CG pitches the other way)."""
    from pipeline.dynamics.modal import impulse_response

    p, _ = rubber6
    kw = dict(direction=(0.35, -0.15, -0.92), impacts=(0.2,), duration=1.0, fs=1200.0, dofs=6)
    f0, at_corner = impulse_response(p, corner="F1L", **kw)
    f1, at_point = impulse_response(p, point=corner_positions(p)[1], **kw)
    np.testing.assert_array_equal(f0, f1)
    np.testing.assert_allclose(at_point.q, at_corner.q, rtol=0, atol=1e-15)
    # The blow's generalised force is linear in its lever arm, so the responses to blows 1 m fore
    # and aft of the CG average to the blow at the CG; their difference is the pure pitch moment's.
    blow = dict(direction=(0, 0, -1), impacts=(0.2,), duration=0.5, dofs=6)
    _, fwd = impulse_response(p, point=(1.0, 0.0, 0.0), **blow)
    _, aft = impulse_response(p, point=(-1.0, 0.0, 0.0), **blow)
    _, cg = impulse_response(p, point=(0.0, 0.0, 0.0), **blow)
    np.testing.assert_allclose(fwd.q + aft.q, 2 * cg.q, rtol=0, atol=1e-12 * np.abs(cg.q).max())
    moment = fwd.q - cg.q
    pitch = list(DOFS6).index("pitch")
    assert np.abs(moment[:, pitch]).max() > 10 * np.abs(moment[:, list(DOFS6).index("roll")]).max()
    with pytest.raises(ValueError, match=r"hammer point must be \(x, y, z\) in m from the CG"):
        impulse_response(p, point=(1.0, 0.0), dofs=6)


@pytest.mark.parametrize("key", SIX_DOF_PRESETS)
def test_six_dof_presets_have_the_rigs_linearised_modes(key):
    """The training model and the virtual rig share the 6-DOF fit: the rig's twin of the
    same healthy config, linearised at its static equilibrium, has the same six modes."""
    from omegaconf import OmegaConf

    from pipeline.rig.campaign import Campaign
    from pipeline.rig.twin import linear_modes

    p, _ = _load(f"calibrated6/{key}")
    c = compose([])
    camp = Campaign(OmegaConf.to_container(c.campaign, resolve=True), screen_from_cfg(to_dict(c)),
                    OmegaConf.to_container(c.exciter, resolve=True))
    n = int(key.removeprefix("config").split("_")[0])
    plan = next(pl for pl in camp.plan() if pl.config == n and pl.condition == "cold" and pl.kind == "hammer")
    rig = sorted(m.freq_hz for m in linear_modes(plan.twin))
    # 0.5 % stiffness scatter per corner on the rig's test, and the laws' tangents at its own equilibrium
    np.testing.assert_allclose(_freqs(linear_model(p, dofs=6)), rig, rtol=0.02)


def _left_right_symmetric(p):
    iso = p.isolators
    same = {k: np.full(4, getattr(iso, k).mean()) for k in ("kz", "kx", "ky", "cz", "cx", "cy")}
    return replace(p, isolators=replace(iso, **same))


def test_in_sync_motors_give_the_four_dof_response_and_no_yaw(rubber6):
    """On a left-right symmetric screen, side motors in phase put no force on sway, roll or
    yaw: the in-plane response of the 6-DOF model is the 4-DOF model's, and the left and
    right x match."""
    p, ex = rubber6
    p = _left_right_symmetric(p)
    ex = replace(ex, drives=(Drive(), Drive()))
    r4 = simulate_exact(linear_model(p), ex.force, 20.0, 400.0, outputs=("acc",))
    r6 = simulate_exact(linear_model(p, dofs=6), replace(ex, dofs=6).force, 20.0, 400.0, outputs=("acc",))
    scale = np.abs(r4.acc).max()
    np.testing.assert_allclose(r6.acc, r4.acc, atol=1e-9 * scale)
    # SENSOR_CHANNELS: F1R_z, F1R_x, F1L_z, F1L_x, ...: yaw would part F1R_x from F1L_x
    np.testing.assert_allclose(r6.acc[:, 1], r6.acc[:, 3], atol=1e-9 * scale)


def test_a_motor_speed_mismatch_excites_yaw_only_in_the_six_dof_model(rubber6):
    p, ex = rubber6
    p = _left_right_symmetric(p)
    ex = replace(ex, drives=(Drive(), Drive(speed_factor=1.01)))
    r4 = simulate_exact(linear_model(p), ex.force, 20.0, 400.0, outputs=("acc",))
    r6 = simulate_exact(linear_model(p, dofs=6), replace(ex, dofs=6).force, 20.0, 400.0, outputs=("acc",))
    yaw4 = np.abs(r4.acc[:, 1] - r4.acc[:, 3]).max()
    yaw6 = np.abs(r6.acc[:, 1] - r6.acc[:, 3]).max()
    assert yaw4 < 1e-9 * np.abs(r4.acc).max()
    assert yaw6 > 1e-3 * np.abs(r6.acc).max()


def test_isolator_config_reads_lateral_shear_and_defaults_it_to_kx():
    node = {"kind": "rubber", "kz": 4e5, "kx": 2e5, "cz": 2e3, "cx": 1e3, "n_per_corner": 2,
            "corners": {"F2R": {"ky": 5e3, "cy": 30.0}}}
    iso = isolators_from_cfg(node)
    np.testing.assert_allclose(iso.ky, [4e5, 4e5, 1e4, 4e5])      # n_per_corner multiplies stiffness
    np.testing.assert_allclose(iso.cy, [1e3, 1e3, 30.0, 1e3])
    np.testing.assert_allclose(iso.scaled(kz=1.0, kx=0.5).ky, [2e5, 2e5, 5e3, 2e5])


def test_six_dof_needs_yaw_inertia_and_the_exact_engine(rubber6):
    p, ex = rubber6
    with pytest.raises(ValueError, match="yaw inertia Jz"):
        linear_model(replace(p, Jz=None), dofs=6)
    with pytest.raises(ValueError, match="4 or 6 DOFs"):
        linear_model(p, dofs=5)
    with pytest.raises(ValueError, match="sim.dofs=6 needs sim.engine=exact"):
        simulate_response(p, replace(ex, dofs=6), engine="rk4")
    with pytest.raises(ValueError, match="dofs must be 4 or 6"):
        replace(ex, dofs=3).validate()
    with pytest.raises(ValueError, match=r"shape \(len\(t\), 6\)"):
        simulate_exact(linear_model(p, dofs=6), ex.force, 1.0, 100.0)


def test_out_of_step_motors_carry_their_offset_at_standstill_and_none_at_speed(rubber6):
    _, ex = rubber6
    d = Drive(desync_deg=60.0, desync_rpm=250.0)
    ex2 = replace(ex, drives=(Drive(), d))
    env = ex2.envelope
    t = np.linspace(0.0, env.duration, 20001)
    w = env.omega(t)
    _, ph = ex2.speeds(t)
    _, ph0 = replace(ex, drives=(Drive(), Drive())).speeds(t)
    offset = np.rad2deg(ph[1] - ph0[1])
    rpm = w * 60.0 / (2.0 * np.pi)
    np.testing.assert_allclose(offset[rpm >= 250.0], 0.0, atol=1e-9)
    np.testing.assert_allclose(offset[rpm < 250.0], 60.0 * (1.0 - rpm[rpm < 250.0] / 250.0), atol=1e-6)
    assert offset[0] == pytest.approx(60.0)
    np.testing.assert_allclose(ph[0], ph0[0])                      # the other motor is untouched


def test_motors_out_of_step_at_low_speed_drive_the_yaw_mode(rubber6):
    """Opposite lateral components cancel only in step: out of step at low speed they
    excite yaw, which the rubber holds at ~2.4 Hz (the rig's run-down shows it)."""
    p, ex = rubber6
    p = _left_right_symmetric(p)

    def yaw_rms(drives):
        r = simulate_exact(linear_model(p, dofs=6), replace(ex, drives=drives, dofs=6).force, ex.envelope.duration,
                           200.0, outputs=("acc",))
        return float(np.std(r.acc[:, 1] - r.acc[:, 3]))

    locked = yaw_rms((Drive(desync_rpm=250.0), Drive(speed_factor=1.001, desync_rpm=250.0)))
    out_of_step = yaw_rms((Drive(desync_deg=-45.0, desync_rpm=250.0),
                           Drive(speed_factor=1.001, desync_deg=70.0, desync_rpm=250.0)))
    # never locked: a 0.1 % speed difference lets the weights drift through every relative phase
    slipping = yaw_rms((Drive(), Drive(speed_factor=1.001)))
    assert out_of_step > 3.0 * locked
    assert slipping > 10.0 * out_of_step


def test_a_locked_motor_keeps_its_phase_at_speed_and_slips_only_out_of_step(rubber6):
    _, ex = rubber6
    env = ex.envelope
    t = np.linspace(0.0, env.duration, 40001)
    ex2 = replace(ex, drives=(Drive(), Drive(speed_factor=1.01, phase_deg=5.0, desync_rpm=250.0)))
    omega, phase = ex2.speeds(t)
    rel = np.rad2deg(phase[1] - phase[0])
    fast = omega[0] * 60.0 / (2.0 * np.pi) >= 250.0
    start = np.flatnonzero(fast)[0]
    steady = fast & (t > t[start] + 1.0)
    # the slip built up below 250 rpm in the start-up, then a constant phase at speed
    assert np.ptp(rel[steady & (t < env.t_stat + env.t_up + 50.0)]) < 1e-6
    slip = np.rad2deg(0.01 * np.trapezoid(np.clip(1 - omega[0][:start] / (250 * 2 * np.pi / 60), 0, 1) * omega[0][:start],
                                          t[:start]))
    assert rel[steady][0] - 5.0 == pytest.approx(slip, rel=1e-3)
    np.testing.assert_allclose(omega[1][fast], omega[0][fast])
