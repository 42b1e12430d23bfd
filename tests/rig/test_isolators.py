"""Isolator force laws: compression-only contact, progressive rubber, preloaded Resatec."""

import numpy as np

from pipeline.config import compose, to_dict
from pipeline.dynamics.config import screen_from_cfg
from pipeline.rig.isolators import IsolatorLaw, LawArrays, contact, static_compression, vertical_force, vertical_tangent
from pipeline.rig.twin import ImpulseForcing, TwinParams, simulate_twin

COIL = IsolatorLaw("coil", 140e3, 90e3, 90e3, 700, 450, 450, name="coil_d20")
RUBBER = IsolatorLaw("rubber", 330e3, 165e3, 165e3, 1650, 825, 825, d_ref=0.03, d_op=0.013, name="rubber_new")
RESATEC = IsolatorLaw("resatec", 266e3, 138e3, 6e6, 1330, 690, 30e3, d0=0.040, s=0.005, name="resatec_new")


def test_a_lifted_corner_carries_no_vertical_force_and_keeps_its_shear():
    """Off its mount a coil or rubber corner has no vertical spring or damper force; its
    shear springs and dampers stay engaged (switching them reinjected energy at landing)."""
    d = np.array([-0.02, -1e-6, 0.0])
    for law in (COIL, RUBBER):
        assert np.all(vertical_force(law, d) == 0.0)
        assert np.all(contact(law, d) == 1.0)
    arr = LawArrays.stack([[COIL, RUBBER, COIL, RUBBER]])
    lifted = np.full((1, 4), -0.01)
    big = np.full((1, 4), 3.0)
    fx, fy, fz = arr.forces(lifted, -big, big * 0.01, big * 0.01, big, big)   # lifted, moving, sheared
    assert np.all(fz == 0)
    laws = (COIL, RUBBER, COIL, RUBBER)
    np.testing.assert_allclose(fx[0], [-(l.kx * 0.03 + l.cx * 3.0) for l in laws], rtol=1e-12)
    np.testing.assert_allclose(fy[0], [-(l.ky * 0.03 + l.cy * 3.0) for l in laws], rtol=1e-12)
    fx, fy, fz = arr.forces(-lifted, 0 * big, 0.001 + 0 * big, 0 * big, 0 * big, 0 * big)
    assert np.all(fz > 0) and np.all(fx < 0)
    # a Resatec's shear fades smoothly as its arms unload
    g = contact(RESATEC, np.array([0.06, 0.04, 0.0]))
    assert 0.99 < g[0] <= 1.0 and np.all(np.diff(g) < 0) and g[2] < 0.02


def test_rubber_is_progressive_and_kz_is_its_tangent_at_the_operating_point():
    d = np.linspace(0.001, 0.03, 30)
    kt = vertical_tangent(RUBBER, d)
    assert np.all(np.diff(kt) > 0)                                   # stiffer with compression
    np.testing.assert_allclose(vertical_tangent(RUBBER, np.array(0.013)), 330e3, rtol=1e-12)
    k0 = RUBBER.k0
    np.testing.assert_allclose(vertical_force(RUBBER, d), k0 * (d + d**3 / (3 * 0.03**2)), rtol=1e-12)
    np.testing.assert_allclose(np.gradient(vertical_force(RUBBER, d), d)[1:-1], kt[1:-1], rtol=2e-3)
    # the static compressions of Table 6 (10-17 mm) under 3.2-5.3 kN per corner
    assert 0.009 < static_compression(RUBBER, 3185.0) < 0.013
    assert 0.013 < static_compression(RUBBER, 5250.0) < 0.018


def test_resatec_static_secant_is_soft_and_dynamic_tangent_stiff():
    d = static_compression(RESATEC, 5250.0)
    assert 0.050 < d < 0.070                                         # ~60 mm (catalogue, Table 6)
    secant = 5250.0 / d
    assert 70e3 < secant < 110e3                                     # ~90 N/mm static
    np.testing.assert_allclose(vertical_tangent(RESATEC, np.array(d)), 266e3, rtol=0.03)   # dynamic
    old = IsolatorLaw("resatec", 292.6e3, 151.8e3, 6.6e6, 1463, 759, 33e3, d0=0.044, s=0.005, name="resatec_old")
    lo, hi = np.array(0.030), np.array(0.065)
    assert vertical_force(old, lo) < vertical_force(RESATEC, lo)     # old: softer at small compression
    assert vertical_tangent(old, hi) > vertical_tangent(RESATEC, hi)  # and stiffer at the operating point


def test_a_lifting_twin_is_in_free_fall():
    c = to_dict(compose([]))
    p = screen_from_cfg(c)
    tp = TwinParams(p, (COIL,) * 4)
    q0 = np.zeros((1, 6))
    q0[0, 2] = 0.02                                                  # 20 mm above the unloaded position
    f = ImpulseForcing([np.array([])], [np.array([])], np.zeros(3), np.array([0, 0, 1.0]))
    r = simulate_twin([tp], f, 0.05, h=1 / 1200, fs=1200, q0=q0)
    np.testing.assert_allclose(r.qdd[0][:10, 2], -p.g, rtol=1e-6)
    assert np.all(np.abs(r.qdd[0][:10, 3:]) < 1e-9)
    assert np.all(r.corner_compression(0)[:10] < 0)


def test_operating_point_sets_the_static_secant_and_the_dynamic_tangent():
    """A calibration gives per corner a load, its compression (static secant) and a tangent
    (dynamic): each law is reshaped to carry the load there with that tangent."""
    import pytest

    from pipeline.rig.isolators import at_operating_point

    load = 4200.0
    for law, d, tangent in ((RESATEC, 0.045, 540e3), (RUBBER, 0.013, 420e3), (COIL, 0.030, 140e3)):
        law = IsolatorLaw(law.law, tangent, law.kx, law.ky, law.cz, law.cx, law.cy, d_ref=law.d_ref,
                          d_op=law.d_op, s=law.s, name=law.name)
        op = at_operating_point(law, load, d)
        assert float(vertical_force(op, np.array(d))) == pytest.approx(load, rel=1e-9), law.law
        assert static_compression(op, load) == pytest.approx(d, abs=1e-8), law.law
        assert float(vertical_tangent(op, np.array(d))) == pytest.approx(tangent, rel=1e-6), law.law
    coil = at_operating_point(COIL, load, 0.035)
    assert coil.d0 == pytest.approx(0.035 - load / COIL.kz)     # the closed-ground ends' seating
    with pytest.raises(ValueError, match="positive load"):
        at_operating_point(COIL, -1.0, 0.01)


def test_the_calibrated_resatec_unloads_within_a_few_W_over_kz_of_rise():
    """The rig's Resatec nearly unloads like a mount that cannot pull: at config 2's
    fitted operating point (F1R cold: 3548 N at 45 mm, tangent 538 N/mm) the rig's law keeps a
    quarter of the load at a rise of W/kz above the static position and under 5 % at 2 W/kz.
    A mount that cannot pull, at the dynamic stiffness, has none left at W/kz."""
    from pipeline.rig.isolators import at_operating_point

    W, d, kz = 3548.1, 0.045, 537592.0
    law = at_operating_point(IsolatorLaw("resatec", kz, 278.9e3, 3.44e6, 2688, 1395, 17194, name="resatec_new"), W, d)
    share = vertical_force(law, d - np.array([0.0, 1.0, 2.0, 3.0]) * W / kz) / W
    np.testing.assert_allclose(share[0], 1.0, rtol=1e-9)
    assert 0.2 < share[1] < 0.35 and share[2] < 0.05 and share[3] < 0.01
    assert np.all(np.diff(share) < 0) and np.all(share > 0)          # smooth, never pulling
