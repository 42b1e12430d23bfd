"""The rig's softplus Resatec law in the training engine (``pipeline.dynamics.contact``):
the rig's force, carried at the preset's static secant, the linear model for small motions."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml

from pipeline.config import compose, to_dict
from pipeline.dynamics.config import excitation_from_cfg, screen_from_cfg
from pipeline.dynamics.contact import corner_arrays, simulate_contact, softplus_laws, softplus_support
from pipeline.dynamics.matrices import linear_model
from pipeline.names import CORNERS
from pipeline.rig.isolators import IsolatorLaw, at_operating_point, contact, vertical_force, vertical_tangent

PRESET = Path(__file__).resolve().parents[2] / "conf" / "isolator" / "calibrated6" / "config2_cold.yaml"


@pytest.fixture(scope="module")
def resatec6():
    c = to_dict(compose(["screen=calibrated6/config2_cold"]))
    p, ex = screen_from_cfg(c), excitation_from_cfg(c)
    return linear_model(p, 6), replace(ex, dofs=6)


def test_the_compiled_force_is_the_rigs_law():
    """``softplus_support`` against ``vertical_force`` and the rig's damper fade, from 10 mm
    short of the preload to 30 mm past the operating point, compressing and springing back."""
    law = at_operating_point(IsolatorLaw(law="resatec", kz=5.4e5, kx=0, ky=0, cz=2700.0, cx=0, cy=0), 3000.0, 0.045)
    d = np.linspace(law.d0 - 0.010, 0.075, 401)
    for rate in (0.0, 0.2, -0.2):
        got = np.array([softplus_support(x, rate, law.kz, law.d0, law.s, law.cz)[0] for x in d])
        want = vertical_force(law, d) + contact(law, d) * law.cz * rate
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-9)


def test_each_corner_carries_its_load_at_the_static_secant_with_the_dynamic_tangent(resatec6):
    """Per corner: F(d_static) = the linear model's static load W, d_static = W / kz_static of
    the calibrated preset, and dF/dd there is the linear model's kz."""
    m, _ = resatec6
    laws = softplus_laws(m, ["resatec"])
    Jc, kc, _ = corner_arrays(m)
    preset = yaml.safe_load(PRESET.read_text())
    for c, corner in enumerate(CORNERS):
        ka, d0, s, d_static, uz = laws[c]
        kz = kc[c, 2]
        load = -kz * uz
        assert uz == pytest.approx(Jc[c, 2] @ m.q_static)
        assert d_static == pytest.approx(load / preset["corners"][corner]["kz_static"], rel=1e-6)
        law = IsolatorLaw(law="resatec", kz=ka, kx=0, ky=0, cz=0, cx=0, cy=0, d0=d0, s=s)
        assert vertical_force(law, np.array(d_static)) == pytest.approx(load, rel=1e-9)
        assert vertical_tangent(law, np.array(d_static)) == pytest.approx(kz, rel=1e-9)
    assert laws[:, 3].mean() == pytest.approx(6.8182 * -laws[:, 4].mean(), rel=1e-3)   # dyn_ratio x linear deflection


def test_the_screen_rests_where_the_linear_model_rests(resatec6):
    m, _ = resatec6
    resp, lifted = simulate_contact(m, lambda t: np.zeros((t.size, 6)), 2.0, 1200.0, softplus=["resatec"])
    assert np.abs(resp.q - m.q_static).max() < 1e-12
    assert not lifted.any()


def test_small_motions_follow_the_linear_law_and_large_ones_do_not(resatec6):
    """At 2 % of the working moment the corners move ~0.1 mm about the static point: the
    tangent is kz, so the displacement is the linear engine's within 0.2 %.  At full weight
    the arms unload through the resonances and the response differs by more than its size."""
    m, ex = resatec6
    small = replace(ex, exciter=replace(ex.exciter, weight_setting=0.02), envelope=replace(ex.envelope, duration=40.0))
    lin, _ = simulate_contact(m, small.force, 40.0, 1200.0)
    soft, lifted = simulate_contact(m, small.force, 40.0, 1200.0, softplus=["resatec"])
    assert not lifted.any()
    np.testing.assert_allclose(soft.disp, lin.disp, atol=2e-3 * np.abs(lin.disp).max())
    T = ex.envelope.duration
    lin, _ = simulate_contact(m, ex.force, T, 1200.0)
    soft, lifted = simulate_contact(m, ex.force, T, 1200.0, softplus=["resatec"])
    assert lifted.any(axis=0).all()                  # every corner's arms unload at some point
    assert np.abs(soft.disp - lin.disp).max() > 0.5 * np.abs(lin.disp).max()
    steady = (soft.t > ex.envelope.t_steady + 10) & (soft.t < ex.envelope.t_coast)
    assert not lifted[steady].any()                  # not at the operating speed


def test_a_preset_without_its_static_secant_is_refused():
    c = to_dict(compose(["isolator=resatec_new"]))
    m = linear_model(screen_from_cfg(c), 4)
    with pytest.raises(ValueError, match=r"resatec_new.*corner F1R.*kz_static or dyn_ratio"):
        softplus_laws(m, ["resatec"])
    with pytest.raises(ValueError, match=r"only \['resatec'\] mounts have one, got \['rubber'\]"):
        softplus_laws(m, ["rubber"])
