"""Calibration: round trip, identifiability flags, residual reporting (pipeline.dynamics.calibration)."""

import math

import numpy as np
import pytest

from pipeline.config import compose, to_dict
from pipeline.dynamics.calibration import (CalibrationBounds, CalibrationTarget, ModeTarget, apply_parameters,
                                           calibrate, lateral_roll_frequencies, pair_modes, predict_with_changes)
from pipeline.dynamics.config import screen_from_cfg
from pipeline.names import CORNERS


@pytest.fixture(scope="module")
def rubber():
    return screen_from_cfg(to_dict(compose(["isolator=rubber_new"])))


def synthetic(base, true, dofs=("z", "roll", "pitch"), r0=1.0):
    tw = apply_parameters(base, true, r0)
    pairs = pair_modes(tw.modes(), list(dofs))
    modes = [ModeTarget(f"RBM {i}", pairs[d].freq_hz, d) for i, d in enumerate(dofs, 1)]
    return CalibrationTarget("synthetic", tw.static_compression(), modes)


TRUE = {"kz_static": 0.9, "kz_static.L": 1.05, "cg_along": -0.1, "dyn_ratio": 1.4, "Jy": 1.1, "Jx": 0.85}


def test_round_trip_recovers_known_parameters(rubber):
    target = synthetic(rubber, TRUE)
    res = calibrate(rubber, target, free=list(TRUE), dyn_ratio0=1.0)
    assert res.success
    for name, v in TRUE.items():
        assert res.parameters[name].value == pytest.approx(v, rel=1e-5, abs=1e-6), name
        assert math.isfinite(res.parameters[name].std_err)
    assert res.goal_met
    assert max(abs(r.gap) for r in res.residuals) < 1e-6
    # the fitted twin reproduces the targets through the public model
    d = res.twin.static_compression()
    for c in CORNERS:
        assert d[c] == pytest.approx(target.static_compression[c], abs=1e-9)


def test_residual_reported_for_every_target(rubber):
    target = synthetic(rubber, TRUE)
    target = CalibrationTarget(target.name, target.static_compression,
                               target.modes + (ModeTarget("RBM 4", 19.4, None, note="yaw"),))
    res = calibrate(rubber, target, free=["kz_static", "cg_along"], dyn_ratio0=1.0)
    labels = [(r.kind, r.label) for r in res.residuals]
    assert labels == [("static", c) for c in CORNERS] + [("freq", f"RBM {i}") for i in range(1, 5)]
    yaw = res.residual("freq", "RBM 4")
    assert yaw.model is None and not yaw.fitted and yaw.within is None
    z = res.residual("freq", "RBM 1")
    assert z.paired_dof == "z" and z.gap == pytest.approx(100 * (z.model - z.measured) / z.measured)


def test_jx_without_roll_target_is_flagged(rubber):
    # symmetric stiffness: roll is decoupled, so nothing but a roll target informs Jx
    target = synthetic(rubber, {"kz_static": 0.9, "Jy": 1.1}, dofs=("z", "pitch"))
    res = calibrate(rubber, target, free=["kz_static", "Jy", "Jx"], dyn_ratio0=1.0)
    assert "Jx" in res.non_identifiable
    assert res.parameters["Jx"].value == 1.0 and math.isinf(res.parameters["Jx"].std_err)
    assert res.parameters["kz_static"].value == pytest.approx(0.9, rel=1e-6)
    assert res.parameters["Jy"].value == pytest.approx(1.1, rel=1e-6)
    assert "kz_static" not in res.non_identifiable and "Jy" not in res.non_identifiable


def test_trade_off_is_detected(rubber):
    # kx and cg_up only enter through the pitch mode here: the data cannot separate them from Jy
    target = synthetic(rubber, {"kz_static": 0.9, "Jy": 1.1}, dofs=("z", "pitch"))
    res = calibrate(rubber, target, free=["kz_static", "Jy", "kx", "cg_up"], dyn_ratio0=1.0)
    flagged = set(res.non_identifiable)
    assert flagged & {"Jy", "kx", "cg_up"}
    assert res.null_directions
    assert res.goal_met           # the fit itself is still exact


def test_parameter_on_bound_is_flagged(rubber):
    target = synthetic(rubber, {"Jx": 0.8})
    res = calibrate(rubber, target, CalibrationBounds({"Jx": (0.95, 1.05)}), free=["Jx"], dyn_ratio0=1.0)
    assert res.parameters["Jx"].value == pytest.approx(0.95)
    assert any("lower bound" in f for f in res.parameters["Jx"].flags)
    assert not res.residual("freq", "RBM 2").within


def test_damping_target_fits_zeta(rubber):
    tw = apply_parameters(rubber, {"zeta": 2.0})
    m = pair_modes(tw.modes(), ["z"])["z"]
    target = CalibrationTarget("damp", {}, [ModeTarget("RBM 1", m.freq_hz, "z", damping_ratio=m.damping_ratio)])
    res = calibrate(rubber, target, free=["zeta"])
    assert res.parameters["zeta"].value == pytest.approx(2.0, rel=1e-4)
    assert res.residual("damping", "RBM 1").gap == pytest.approx(0.0, abs=1e-3)


def test_static_and_dynamic_stiffness_are_separate(rubber):
    tw = apply_parameters(rubber, {"dyn_ratio": 3.0}, dyn_ratio0=1.0)
    np.testing.assert_allclose(tw.screen.isolators.kz, 3.0 * tw.kz_static)
    np.testing.assert_allclose(tw.kz_static, rubber.isolators.kz)
    # compression from the static stiffness, frequencies from the dynamic one
    assert tw.static_compression()["F2R"] > 0.01
    assert pair_modes(tw.modes(), ["z"])["z"].freq_hz == pytest.approx(
        np.sqrt(3.0) * pair_modes(apply_parameters(rubber, {}).modes(), ["z"])["z"].freq_hz, rel=1e-6)


def test_bad_inputs_are_refused(rubber):
    with pytest.raises(ValueError, match="unknown calibration parameter"):
        calibrate(rubber, synthetic(rubber, {}), free=["mass"])
    with pytest.raises(ValueError, match="unknown corner"):
        CalibrationTarget("x", {"F3R": 0.01})
    with pytest.raises(ValueError, match="same model DOF"):
        CalibrationTarget("x", {}, [ModeTarget("a", 5.0, "z"), ModeTarget("b", 6.0, "z")])
    with pytest.raises(ValueError, match="lower < upper"):
        CalibrationBounds({"Jx": (1.2, 0.8)}).get("Jx")


def test_changes_and_lateral_diagnostic(rubber):
    tw = apply_parameters(rubber, {})
    ch = predict_with_changes(tw, {"F2R": {"kz": 0.5, "kx": 0.8, "kind": "coil"}})
    assert ch.screen.isolators.kz[CORNERS.index("F2R")] == pytest.approx(0.5 * rubber.isolators.kz[2])
    assert ch.kz_static[2] == pytest.approx(0.5 * tw.kz_static[2])
    assert ch.screen.isolators.kind[2] == "coil"
    assert ch.static_compression()["F2R"] > tw.static_compression()["F2R"]
    lo, hi = lateral_roll_frequencies(rubber)
    roll = pair_modes(apply_parameters(rubber, {}).modes(), ["roll"])["roll"].freq_hz
    assert lo < roll < hi
