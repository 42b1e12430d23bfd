"""The 6-DOF twin reduces to the 4-DOF model (the role ADAMS played in thesis 2.3.4)."""

import numpy as np

from pipeline.config import compose, to_dict
from pipeline.dynamics import linear_model, simulate_exact
from pipeline.dynamics.config import excitation_from_cfg, screen_from_cfg
from pipeline.dynamics.params import Isolators
from pipeline.rig.isolators import IsolatorLaw, static_compression
from pipeline.rig.twin import DOF4_IN_6, MotorForcing, TwinParams, simulate_twin

T = 8.0
FS = 1200.0


def _setup(overrides=(), weight=0.1):
    c = to_dict(compose([f"exciter.weight_setting={weight}", "exciter.g=[0.1,0.1]", "envelope.duration=8",
                         "envelope.t_stat=0.5", "envelope.t_up=2", "envelope.t_down=3", *overrides]))
    p, ex = screen_from_cfg(c), excitation_from_cfg(c)
    S = ex.exciter.weight_setting * ex.exciter.working_moment / 2

    def speeds(t):
        w, ph = ex.speeds(t)
        return ph, w, np.zeros_like(w)

    pos = np.array([[[ex.exciter.f, g, ex.exciter.e] for g in ex.exciter.g]])
    forcing = MotorForcing([speeds], np.array([S]), pos, alpha_deg=ex.exciter.alpha_deg, tangential=False, lateral=False)
    return p, ex, forcing


def _rel(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def test_linear_twin_matches_4dof_model():
    p, ex, forcing = _setup()
    iso = p.isolators
    # linearised isolators; lateral stiffness negligible so roll does not couple into y
    laws = tuple(IsolatorLaw("linear", iso.kz[i], iso.kx[i], 1e-3 * iso.kx[i], iso.cz[i], iso.cx[i], 1e-3 * iso.cx[i])
                 for i in range(4))
    tw = simulate_twin([TwinParams(p, laws)], forcing, T, h=1 / FS, fs=FS)
    ref = simulate_exact(linear_model(p), ex.force, T, FS)
    a6 = tw.qdd[0][:, DOF4_IN_6].astype(float)
    q6 = tw.q[0][:, DOF4_IN_6].astype(float)
    np.testing.assert_allclose(q6[0], ref.q[0], rtol=1e-6, atol=1e-9)           # same static equilibrium
    for i, name in enumerate(("x", "z", "pitch", "roll")):
        assert _rel(a6[:, i], ref.qdd[:, i]) < 0.01, name
        assert _rel(q6[:, i] - q6[0, i], ref.q[:, i] - ref.q[0, i]) < 0.01, name
    # and the vertical corner accelerations (the x channels also see the twin's yaw)
    acc = tw.sensor_acc(0)
    assert _rel(acc[:, 0::2], ref.acc[:, 0::2]) < 0.01


def test_nonlinear_rubber_twin_at_small_amplitude_matches_tangent_model():
    p, ex, forcing = _setup(weight=0.02)
    iso = p.isolators
    laws = tuple(IsolatorLaw("rubber", iso.kz[i], iso.kx[i], 1e-3 * iso.kx[i], iso.cz[i], iso.cx[i], 1e-3 * iso.cx[i],
                             d_ref=0.03, d_op=0.013) for i in range(4))
    tp = TwinParams(p, laws)
    tw = simulate_twin([tp], forcing, T, h=1 / FS, fs=FS)
    d_static = tw.corner_compression(0)[0]
    # the 4-DOF model with each corner's tangent stiffness at its static compression
    kt = np.array([float(np.asarray(laws[i].k0 * (1 + (d_static[i] / 0.03) ** 2))) for i in range(4)])
    p4 = p.with_isolators(Isolators(kz=kt, kx=iso.kx, cz=iso.cz, cx=iso.cx, kind=iso.kind))
    ref = simulate_exact(linear_model(p4), ex.force, T, FS)
    a6 = tw.qdd[0][:, DOF4_IN_6].astype(float)
    for i, name in enumerate(("x", "z", "pitch")):
        assert _rel(a6[:, i], ref.qdd[:, i]) < 0.03, name
    assert static_compression(laws[2], 5000.0) > 0
