"""The calibrate stage on the real Tables 6/8 targets, and its Hydra-usable outputs."""

import shutil

import pytest

from pipeline.config import compose, to_dict
from pipeline.dynamics.config import screen_from_cfg
from pipeline.dynamics.calibration import pair_modes
from pipeline.dynamics.modal import modal_analysis
from pipeline.paths import repo_root
from pipeline.stages import calibrate as stage


@pytest.fixture(scope="module")
def cal():
    c = to_dict(compose([]))
    return stage.calibrate_all(c["calibration"], c["screen"])


def test_goal_on_table_6_and_8(cal):
    """Every fitted RBM within 5 %; compressions as close as the 4-DOF model allows.

    What is *not* reached, by physics, not by the fit:
    - roll (RBM 2) of configs 2 and 5: the 4-DOF roll is restrained by kz alone, its
      ratio to the bounce is ~sqrt(m (w/2)^2 / Jx) <= 1.11 with Jx >= 70 %; Table 8 has
      1.56-1.69.  Left out of the fit (fit: auto), reported ~40 % low.
    - Resatec RBM 3 (~19.4 Hz) is lateral/yaw: no such DOF; reported, not fitted.
    - compressions: a rigid body puts them on a plane, so Table 6's twist leaves
      |F1R+F2L-F1L-F2R|/4 at every corner (2.0 mm for config 2, 5 cold; 1.75-2.25 mm for 9);
      config 9 ends at <= 3.0 mm because its roll target pulls Jx to its bound.
    """
    for key, res in cal.results.items():
        fitted = [r for r in res.residuals if r.kind == "freq" and r.fitted]
        assert fitted, key
        assert all(abs(r.gap) <= 5.0 for r in fitted), (key, [(r.label, r.gap) for r in fitted])
        static = [abs(r.gap) for r in res.residuals if r.kind == "static"]
        limit = 3.05 if key.startswith("config9") else 2.05
        assert max(static) <= limit, (key, static)
    for key in ("config2_cold", "config2_hot", "config5_cold", "config5_hot"):
        roll = cal.results[key].residual("freq", "RBM 2")
        assert not roll.fitted and not roll.within and "not fitted" in roll.note
    for key in ("config9_cold", "config9_hot"):
        assert cal.results[key].residual("freq", "RBM 2").fitted
    yaw = cal.results["config2_cold"].residual("freq", "RBM 3")
    assert yaw.model is None and yaw.paired_dof is None


def test_fitted_physics_is_plausible(cal):
    r2 = cal.results["config2_cold"].twin
    assert 4.0 < r2.dyn_ratio < 10.0                    # Resatec: dynamic far stiffer than static
    assert 60e3 < r2.kz_static.mean() < 100e3          # ~90 N/mm catalogue static
    r5 = cal.results["config5_cold"].twin
    assert 1.0 <= r5.dyn_ratio <= 1.15
    assert 120e3 < r5.screen.isolators.kz.mean() < 150e3   # Ø20 spring: 140 N/mm calculated
    for key in ("config2_hot", "config9_hot"):         # elastomers soften when hot
        cold = cal.results[key.replace("hot", "cold")].twin.screen.isolators.kz.mean()
        assert cal.results[key].twin.screen.isolators.kz.mean() < cold
    assert {ch.config for ch in cal.checks} == {1, 3, 4, 6, 7, 8}


def test_report_tables(cal):
    md = stage.report_markdown(cal)
    assert "| 5 | cold | fit | RBM 3 | pitch | 5.16 |" in md
    assert "none (not representable)" in md
    assert "4-DOF model (training presets) vs Table 6" in md and "4-DOF model (training presets) vs Table 8" in md
    assert "6-DOF twin (the virtual rig) vs Table 8" in md and "| 2 | cold | fit | RBM 3 | lateral | 19.37 |" in md


def test_six_dof_twin_reaches_every_table_8_mode(cal):
    """With lateral stiffness and yaw the twin fits every RBM Table 8 lists within 5 %: the
    roll of the coil and rubber configs and the Resatec's RBM 3 included, with the
    compressions as close as a rigid body allows (config 9 hot: 2.7 mm, see the 4-DOF case)."""
    assert set(cal.twins) == set(cal.results)
    for key, res in cal.twins.items():
        freq = [r for r in res.residuals if r.kind == "freq"]
        assert len(freq) == 3 and all(r.fitted and r.model is not None for r in freq), key
        assert all(abs(r.gap) <= 5.0 for r in freq), (key, [(r.label, r.gap) for r in freq])
        static = [abs(r.gap) for r in res.residuals if r.kind == "static"]
        assert max(static) <= (2.75 if key == "config9_hot" else 2.05), (key, static)
        assert res.twin.six_dof and res.twin.ky is not None
    # Shapes the pairing relied on: the coil's roll is a roll mode, the Resatec's RBM 3 yaws.
    assert cal.twins["config5_cold"].residual("freq", "RBM 2").paired_dof == "roll"
    resatec = cal.twins["config2_cold"].twin
    yaw = pair_modes(resatec.modes(), ["lateral"])["lateral"]
    assert yaw.energy["yaw"] > 0.5 and 18.4 < yaw.freq_hz < 20.4
    # The Resatec is far stiffer laterally than in shear along x; a coil about isotropic.
    assert resatec.ky.mean() > 5 * resatec.screen.isolators.kx.mean()
    coil = cal.twins["config5_cold"].twin
    assert 0.8 < coil.ky.mean() / coil.screen.isolators.kx.mean() < 1.6
    assert {ch.config for ch in cal.twin_checks} == {1, 3, 4, 6, 7, 8}


def test_written_presets_compose(tmp_path, monkeypatch):
    """The stage writes Hydra files that compose as a screen option into the same twin."""
    root = tmp_path / "repo"
    shutil.copytree(repo_root() / "conf", root / "conf")
    monkeypatch.setenv("SCREENWATCH_ROOT", str(root))
    cfg = compose([])
    cal = stage.run(cfg)
    assert (root / "reports" / "calibration" / "calibration.md").exists()
    assert (root / "reports" / "calibration" / "calibration.json").exists()
    table = (root / "conf" / "campaign" / "calibrated_twin.yaml").read_text()
    assert "kz_static" in table
    for key in ("config2_cold", "config9_hot"):
        c = to_dict(compose([f"screen=calibrated/{key}"]))
        p = screen_from_cfg(c)
        res = cal.results[key]
        assert p.a == pytest.approx(res.twin.screen.a, abs=1e-5)
        assert p.Jx == pytest.approx(res.twin.screen.Jx, rel=1e-6)
        assert c["isolator"]["corners"]["F2R"]["kz_static"] == pytest.approx(res.twin.kz_static[2], rel=1e-6)
        z_fit = pair_modes(res.twin.modes(), ["z"])["z"].freq_hz
        z_cfg = pair_modes(modal_analysis(p), ["z"])["z"].freq_hz
        assert z_cfg == pytest.approx(z_fit, rel=1e-5)
