"""A test in the wrong units, or with metadata no input can be read from, is refused by name,
and the rest of the batch is scored."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pipeline.io.measurement import Measurement, write_measurement
from pipeline.names import CORNERS, RPM_CHANNELS
from pipeline.scoring import ScoreConfig, load_locator, score_paths
from pipeline.scoring.locator import check_input_meta
from pipeline.scoring.plausibility import G0, implausible, steady_motion
from tests.scoring.helpers import measurement


def _linear_stroke(stroke_m=8e-3, rpm=960.0, fs=1200.0, seconds=20.0, angle_deg=45.0) -> Measurement:
    """Every corner on the same straight stroke at shaft speed: a = (stroke/2) w^2 sin(w t)."""
    t = np.arange(int(seconds * fs)) / fs
    w = rpm / 60.0 * 2 * np.pi
    a = stroke_m / 2 * w ** 2 * np.sin(w * t)
    th = np.deg2rad(angle_deg)
    data = {}
    for c in CORNERS:
        data[f"{c}_x"], data[f"{c}_z"] = a * np.cos(th), a * np.sin(th)
    for c in RPM_CHANNELS:
        data[c] = np.full(t.size, rpm)
    return Measurement(pd.DataFrame(data), fs, {})


def test_steady_motion_is_the_thesis_g_force_of_a_known_stroke():
    # Section 2.2: g = A w^2 / g0 with A = stroke / 2; 8 mm at 960 rpm is 4.12 g
    s = steady_motion(_linear_stroke())
    w = 960.0 / 60 * 2 * np.pi
    assert s["g"] == pytest.approx(4e-3 * w ** 2 / G0, rel=1e-3)
    assert s["rpm"] == pytest.approx(960.0) and s["freq_hz"] == pytest.approx(16.0, abs=0.25)
    assert implausible(_linear_stroke()) is None


def test_units_and_rate_slips_are_named():
    m = _linear_stroke()
    in_g = Measurement(m.data.assign(**{c: m.data[c] / G0 for c in m.data if c not in RPM_CHANNELS}), m.fs, {})
    assert "0.42 g at 960 rpm is outside the 1-20 g a running screen makes: are the accelerations in g, not m/s²" \
        in implausible(in_g)
    in_mm = Measurement(m.data.assign(**{c: m.data[c] * 1000 for c in m.data if c not in RPM_CHANNELS}), m.fs, {})
    assert "4.12e+03 g" in implausible(in_mm) and "in mm/s², not m/s²" in implausible(in_mm)
    # every other sample kept but still stamped 1200 Hz: each cycle spans half the samples, so the
    # stroke reads at 32 Hz while the speed channel's values still say 16 Hz
    halved = Measurement(m.data.iloc[::2].reset_index(drop=True), m.fs, {})
    assert implausible(halved) == ("steady vibration at 32.00 Hz but the speed channel says 960 rpm (16.00 Hz): "
                                   "the sampling rate (1200 Hz) or the speed channel is wrong")


def test_a_flagged_channel_is_not_read_and_a_screen_with_none_unflagged_is_not_judged():
    m = _linear_stroke()
    m.data["F1R_z"] *= 1000.0                       # a saturated channel's numbers mean nothing
    m.flag("saturated", "F1R_z", 0.0, m.duration)
    assert steady_motion(m)["g"] == pytest.approx(steady_motion(_linear_stroke())["g"])
    for c in CORNERS:
        m.flag("masked", f"{c}_x", 0.0, m.duration)
    assert steady_motion(m) is None and implausible(m) is None


@pytest.mark.parametrize("meta, message", [
    ({"temperatures": {"F1R": "warm"}}, "metadata temperatures.F1R = 'warm' is not a number"),
    ({"temperatures": {"F1R": 285.3, "F1L": 12.0}}, r"metadata temperatures.F1R = 285.3 °C is outside -40 to 90 °C \(kelvin\?\)"),
    ({"motor_temperatures": {"L": [40]}}, r"metadata motor_temperatures.L = \[40\] is not a number"),
    ({"iso_temp_c": True}, "metadata iso_temp_c = True is not a number"),
    ({"weight_setting": 90}, r"metadata weight_setting = 90 is outside the fraction \(0, 2\] of full unbalance \(a percentage\?\)"),
    ({"weight_setting": 0.0}, r"weight_setting = 0 is outside the fraction"),
])
def test_metadata_a_model_input_is_read_from_is_checked(meta, message):
    with pytest.raises(ValueError, match=message):
        check_input_meta(meta)


def test_unknown_and_plausible_metadata_pass():
    check_input_meta({"temperatures": {"F1R": None, "F1L": float("nan"), "F2R": 55.0, "F2L": "11.5"},
                      "motor_temperatures": {"L": 80.0}, "weight_setting": 0.9})
    check_input_meta({})


def test_a_batch_goes_on_past_bad_metadata_and_wrong_units(bundle, tmp_path):
    good = measurement(seed=1, factor=0.9)
    files = {"good": write_measurement(good, tmp_path / "good.parquet")}
    files["warm"] = write_measurement(measurement(seed=2, temperatures={c: "warm" for c in CORNERS}),
                                      tmp_path / "warm.parquet")
    files["kelvin"] = write_measurement(measurement(seed=3, temperatures={c: 285.15 for c in CORNERS}),
                                        tmp_path / "kelvin.parquet")
    scaled = good.data.assign(**{c: good.data[c] * 1000 for c in good.data if c not in RPM_CHANNELS})
    files["mm"] = write_measurement(Measurement(scaled, good.fs, dict(good.meta)), tmp_path / "mm.parquet")
    res = score_paths(list(files.values()), load_locator(bundle), ScoreConfig(plots=False))
    t = res.table.set_index(res.table["file"].str.rsplit("/", n=1).str[-1])
    assert t["status"].to_dict() == {"good.parquet": "ok", "warm.parquet": "error", "kelvin.parquet": "error",
                                     "mm.parquet": "unscorable"}
    assert t.loc["warm.parquet", "reason"].endswith("warm.parquet: metadata temperatures.F1R = 'warm' is not a number")
    assert "temperatures.F1R = 285.15 °C is outside -40 to 90 °C (kelvin?)" in t.loc["kelvin.parquet", "reason"]
    assert "are the accelerations in mm/s², not m/s²?" in t.loc["mm.parquet", "reason"]
    # the check can be turned off: the same test in mm/s² then scores
    off = score_paths([files["mm"]], load_locator(bundle), ScoreConfig(plots=False, check_units=False))
    assert off.table["status"].tolist() == ["ok"]


def test_a_stiffness_loss_past_all_of_it_is_flagged():
    from pipeline.scoring.score import _impossible_dk

    assert _impossible_dk({"dk_est_F1R": -1.43, "dk_est_F1L": -0.99, "dk_est_F2R": 0.3, "dk_est_F2L": -1.0}) == (
        "impossible dk_est (F1R -143%, F2L -100%): the test is outside what the model learnt")
    assert _impossible_dk({f"dk_est_{c}": -0.25 for c in CORNERS}) == ""
