"""Mode slots: a vanished peak leaves its own mode empty instead of renaming the others."""

import numpy as np
import pandas as pd
import pytest

from pipeline.learn.corner_state import CornerStateModel
from pipeline.learn.gbt import make_hgb
from pipeline.learn.mlp import make_mlp
from pipeline.learn.svm import make_svm
from pipeline.learn.modes import ModeBands, modes_step, signal_family
from pipeline.names import DK_COLUMNS, ISOLATOR_KINDS

MODES = np.log([1.8, 4.7, 8.3])      # the normalised modes of the toy screen, log Hz


def _table(peaks, kind="rubber", signal="stop.yaw_F2"):
    """One signal's three frequency-ordered slots (normalised log f, NaN = no peak), widths
    of 0.1 x the slot number so a test can see which peak a mode slot took."""
    P = np.asarray(peaks, dtype=float)
    cols = {}
    for s in range(3):
        cols[f"{signal}.peak{s + 1}.freq"] = P[:, s]
        cols[f"{signal}.peak{s + 1}.width"] = np.where(np.isfinite(P[:, s]), 0.1 * (s + 1), np.nan)
    cols["share.stop.F1R_z.peak1.mag"] = np.full(len(P), 0.25)
    for k in ISOLATOR_KINDS:
        cols[f"input.type_{k}"] = np.full(len(P), float(k == kind))
    return pd.DataFrame(cols)


def test_a_missing_mode_leaves_its_slot_empty_and_the_others_in_place():
    healthy = _table(np.tile(MODES, (20, 1)) + np.linspace(-0.01, 0.01, 20)[:, None])
    mb = ModeBands(max_modes=4, min_gap=0.05, min_support=0.1).fit(healthy, ["none"] * 20)
    np.testing.assert_allclose(mb.modes_[("rubber", "stop.yaw_F2")], MODES, atol=1e-12)
    # A hot rubber screen that does not bounce: no 1.8 Hz peak, so its 4.7 Hz mode sits in
    # slot peak1 and a 12 Hz peak has come up into peak3.
    hot = _table([[MODES[1], MODES[2], np.log(12.0)]])
    out = mb.transform(hot)
    assert np.isnan(out["mode.stop.yaw_F2.m1.freq"].item())
    assert out["mode.stop.yaw_F2.m2.freq"].item() == pytest.approx(MODES[1])
    assert out["mode.stop.yaw_F2.m2.width"].item() == pytest.approx(0.1)      # it was peak1
    # 12 Hz lies nearer 8.3 Hz than any other mode: it competes for m3 and loses, being further
    assert out["mode.stop.yaw_F2.m3.freq"].item() == pytest.approx(MODES[2])
    assert out["mode.stop.yaw_F2.m3.width"].item() == pytest.approx(0.2)
    # The peakN frequencies and widths are replaced; the other columns pass through unchanged.
    assert not [c for c in out.columns if ".peak" in c and not c.startswith("share.")]
    assert out["share.stop.F1R_z.peak1.mag"].item() == 0.25
    assert list(out.columns) == list(mb.get_feature_names_out())
    # Three modes found, so no m4 column: a slot no training row fills is not returned.
    assert "mode.stop.yaw_F2.m4.freq" not in out.columns


def test_modes_come_from_the_baseline_rows_and_from_each_isolator_type():
    healthy = _table(np.tile(MODES, (20, 1)))
    # Faulty runs with a peak at 3 Hz in every row: not a mode of the healthy screen.
    faulty = _table(np.tile(np.log([1.8, 3.0, 4.7]), (20, 1)))
    coil = _table(np.tile(np.log([2.5, 5.0, np.nan]), (20, 1)), kind="coil")
    X = pd.concat([healthy, faulty, coil], ignore_index=True)
    y = ["none"] * 20 + ["F1R"] * 20 + ["none"] * 20
    mb = ModeBands().fit(X, y)
    np.testing.assert_allclose(mb.modes_[("rubber", "stop.yaw_F2")], MODES)
    np.testing.assert_allclose(mb.modes_[("coil", "stop.yaw_F2")], np.log([2.5, 5.0]))
    assert ("resatec", "stop.yaw_F2") not in mb.modes_
    # Without labels every row counts, and the 3 Hz peak becomes a mode of its own.
    assert np.log(3.0) in ModeBands().fit(X).modes_[("rubber", "stop.yaw_F2")]
    # A row of an unknown type gets no mode slots.
    unknown = _table([MODES]).assign(**{f"input.type_{k}": np.nan for k in ISOLATOR_KINDS})
    assert mb.transform(unknown).filter(like="mode.").isna().all(axis=None)


def test_the_four_corners_and_the_two_sides_share_their_modes():
    assert signal_family("stop.F2L_z") == "stop.C_z" == signal_family("stop.F1R_z")
    assert signal_family("start.pitch_L") == "start.pitch" == signal_family("start.pitch_R")
    assert signal_family("stop.yaw_F1") == "stop.yaw"
    # F1R alone shows the 8.3 Hz mode; pooled with F2L (which shows the two lower) it is kept
    # for both, so a corner contrast compares the same mode at two corners.
    a = _table(np.tile([MODES[0], MODES[1], np.nan], (10, 1)), signal="stop.F2L_z")
    b = _table(np.tile([MODES[0], MODES[2], np.nan], (10, 1)), signal="stop.F1R_z")
    X = pd.concat([a, b.filter(regex=r"^stop\.F1R_z")], axis=1)
    mb = ModeBands(min_support=0.2).fit(X, ["none"] * 10)
    for c in ("F2L", "F1R"):
        np.testing.assert_allclose(mb.modes_[("rubber", f"stop.{c}_z")], MODES)
    # A family member with fewer slots (one no training row filled was dropped upstream)
    short = ModeBands(min_support=0.2).fit(X.drop(columns=["stop.F1R_z.peak3.freq", "stop.F1R_z.peak3.width"]),
                                           ["none"] * 10)
    np.testing.assert_allclose(short.modes_[("rubber", "stop.F1R_z")], MODES)
    assert short.slots_["stop.F1R_z"] == [1, 2] and short.slots_["stop.F2L_z"] == [1, 2, 3]


def test_errors_name_the_problem():
    X = _table([MODES])
    with pytest.raises(TypeError, match="ModeBands works on named feature columns: pass a pandas DataFrame, not ndarray"):
        ModeBands().fit(X.to_numpy())
    with pytest.raises(ValueError, match=r"isolator type columns \['input.type_resatec'\] are absent"):
        ModeBands().fit(X.drop(columns="input.type_resatec"))
    with pytest.raises(ValueError, match="max_modes must be >= 1"):
        ModeBands(max_modes=0).fit(X)
    with pytest.raises(ValueError, match="input lacks 1 columns seen in fit"):
        ModeBands().fit(X).transform(X.drop(columns="stop.yaw_F2.peak3.freq"))
    with pytest.raises(ValueError, match="modes needs physics"):
        make_hgb(physics=None, modes=True)
    for make in (make_mlp, make_svm):   # the one front end (pipeline.learn.prep) of every model
        with pytest.raises(ValueError, match="modes needs physics"):
            make(physics=None, modes={})
    with pytest.raises(ValueError, match="modes needs physics"):
        CornerStateModel(modes=True).fit(X, pd.DataFrame(np.zeros((1, 4)), columns=list(DK_COLUMNS)))
    assert modes_step(None) == [] and modes_step(False) == []
    assert modes_step({"max_modes": 2})[0][1].max_modes == 2
