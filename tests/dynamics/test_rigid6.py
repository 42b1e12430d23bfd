"""The linearised 6-DOF rigid body: closed forms where the DOFs decouple."""

import numpy as np
import pytest

from pipeline.dynamics.rigid6 import corner_matrix6, energy_in, modal_analysis6

M, JY, JX, JZ = 1720.0, 1700.0, 670.0, 1960.0
A, W = 1.5, 1.0                 # corners at x = +-A, y = +-W/2, in the CG's plane (c = 0)
CORNERS = np.array([[A, -W / 2, 0.0], [A, W / 2, 0.0], [-A, -W / 2, 0.0], [-A, W / 2, 0.0]])


def test_stiffness_is_symmetric_and_rigid_translation_loads_the_sum():
    kx, ky, kz = [1e5] * 4, [3e5] * 4, [5e5] * 4
    K = corner_matrix6(CORNERS, kx, ky, kz)
    np.testing.assert_allclose(K, K.T)
    assert np.all(np.linalg.eigvalsh(K) > 0)
    np.testing.assert_allclose(np.diag(K)[:3], [4e5, 12e5, 20e5])


def test_decoupled_modes_have_the_closed_form_frequencies():
    kx, ky, kz = 1e5, 3e5, 5e5
    modes = modal_analysis6(M, JY, JX, JZ, CORNERS, ([kx] * 4, [ky] * 4, [kz] * 4))
    f = {m.dof: m.freq_hz for m in modes}
    two_pi = 2 * np.pi
    assert f["x"] == pytest.approx(np.sqrt(4 * kx / M) / two_pi, rel=1e-9)
    assert f["y"] == pytest.approx(np.sqrt(4 * ky / M) / two_pi, rel=1e-9)
    assert f["z"] == pytest.approx(np.sqrt(4 * kz / M) / two_pi, rel=1e-9)
    assert f["pitch"] == pytest.approx(np.sqrt(4 * kz * A**2 / JY) / two_pi, rel=1e-9)
    assert f["roll"] == pytest.approx(np.sqrt(4 * kz * (W / 2) ** 2 / JX) / two_pi, rel=1e-9)
    assert f["yaw"] == pytest.approx(np.sqrt(4 * (kx * (W / 2) ** 2 + ky * A**2) / JZ) / two_pi, rel=1e-9)
    assert all(m.damping_ratio == 0.0 for m in modes)


def test_lateral_stiffness_below_the_cg_couples_roll_with_sway():
    """Isolators 0.7 m under the CG: ky adds ky c^2 to the roll about the CG, and the roll
    splits into a low sway-rocking and a high roll mode around the uncoupled values."""
    below = CORNERS - [0.0, 0.0, 0.7]
    kz, ky = 5e5, 3e5
    modes = modal_analysis6(M, JY, JX, JZ, below, ([1e5] * 4, [ky] * 4, [kz] * 4))
    sway = min(modes, key=lambda m: -energy_in(m, "y"))
    roll = min(modes, key=lambda m: -m.energy["roll"])
    f_roll_cg = np.sqrt(4 * (kz * (W / 2) ** 2 + ky * 0.7**2) / JX) / (2 * np.pi)
    assert roll.freq_hz > f_roll_cg > sway.freq_hz
    assert roll.energy["y"] > 0.01 and sway.energy["roll"] > 0.01
    assert energy_in(sway, "lateral") >= sway.energy["y"]


def test_damping_gives_the_damping_ratio_of_a_single_dof():
    kz, cz = 5e5, 2e3
    modes = modal_analysis6(M, JY, JX, JZ, CORNERS, ([1e5] * 4, [3e5] * 4, [kz] * 4),
                            ([0.0] * 4, [0.0] * 4, [cz] * 4))
    z = next(m for m in modes if m.dof == "z")
    assert z.damping_ratio == pytest.approx(4 * cz / (2 * np.sqrt(4 * kz * M)), rel=1e-9)
