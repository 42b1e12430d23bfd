"""Bad parameters are refused with a message that names the problem."""

import json
import subprocess
import sys

import numpy as np
import pytest

from pipeline.dynamics import Envelope, Isolators, ScreenParams, linear_model
from tests.dynamics.conftest import load

ISO = Isolators(kz=3e5, kx=1.5e5, cz=1e3, cx=5e2)


def test_negative_mass_refused():
    with pytest.raises(ValueError, match="mass must be positive"):
        linear_model(ScreenParams(mass=-10, Jy=1, Jx=1, a=1, b=1, c=0.5, w=1, isolators=ISO))


def test_zero_stiffness_refused():
    iso = Isolators(kz=[3e5, 0.0, 3e5, 3e5], kx=1e5, cz=0, cx=0)
    with pytest.raises(ValueError, match=r"stiffness kz must be positive.*F1L"):
        linear_model(ScreenParams(mass=10, Jy=1, Jx=1, a=1, b=1, c=0.5, w=1, isolators=iso))


def test_envelope_longer_than_run_refused():
    with pytest.raises(ValueError, match="envelope is longer than the run"):
        Envelope(rpm_op=960, t_stat=5, t_up=4, t_down=30, duration=40).validate()


def test_config_unknown_corner_refused():
    with pytest.raises(ValueError, match="unknown corner"):
        load("+isolator.corners.F3X.kz=1")


def test_per_corner_override_from_config():
    p, _ = load("isolator=coil_d20", "+isolator.corners.F2R={kz:115000.0,kx:80000.0,kind:coil}")
    assert p.isolators.kz.tolist() == [140000.0, 140000.0, 115000.0, 140000.0]


def test_large_screen_has_seven_springs_per_corner():
    p, ex = load("screen=large_screen")
    assert np.allclose(p.isolators.kz, 7 * 230500.0)
    assert ex.exciter.kind == "gearbox" and len(ex.exciter.g) == 3
    assert ex.envelope.duration == 302.0


def test_modal_cli_json():
    out = subprocess.run([sys.executable, "-m", "pipeline.cli", "modal", "screen=large_screen", "format=json"],
                         capture_output=True, text=True, check=True).stdout
    modes = json.loads(out)
    assert sorted(m["dof"] for m in modes) == ["pitch", "roll", "x", "z"]
    z = next(m for m in modes if m["dof"] == "z")
    # 7 x 230.5 kN/m per corner on 34 250 kg: sqrt(4 k / m) / 2 pi ~ 2.2 Hz, the thesis's "±2 Hz" decay.
    assert 2.0 < z["freq_hz"] < 2.3
    assert all(0 < m["damping_ratio"] < 0.2 for m in modes)


def test_cli_bad_value_is_one_line():
    res = subprocess.run([sys.executable, "-m", "pipeline.cli", "modal", "screen.mass=-3"],
                         capture_output=True, text=True)
    assert res.returncode == 1
    lines = [l for l in res.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and "mass must be positive" in lines[0] and "log:" in lines[0]

