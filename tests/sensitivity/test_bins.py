"""Feature-name parser and the 23 bins of Figure 80."""

from __future__ import annotations

import pytest

from pipeline.features.dictionary import feature_columns as all_feature_columns_emitted  # the names the features emit
from pipeline.features.config import FeatureConfig, OdsConfig
from pipeline.sensitivity.bins import (BIN_IDS, feature_bin, feature_columns, feature_info, parse_feature,
                                       table_cells, try_parse)


def all_feature_columns() -> list[str]:
    """The thesis's features: what the extractor emits without screenwatch's FDD columns."""
    return all_feature_columns_emitted(FeatureConfig(ods=OdsConfig(enabled=False)))


def test_23_bins_in_figure_80_order():
    assert len(BIN_IDS) == 23 and len(set(BIN_IDS)) == 23
    assert BIN_IDS[:5] == ("start.sensor.freq", "start.sensor.mag", "start.sensor.width", "start.sensor.rms_peak",
                           "start.sensor.rms_psd")
    assert BIN_IDS[10:13] == ("steady.orbit.angle", "steady.orbit.width", "steady.orbit.length")
    assert BIN_IDS[-1] == "stop.rbm.rms_psd"


def test_every_feature_has_a_bin_and_every_bin_a_feature():
    cols = all_feature_columns()
    assert len(cols) == 376          # "a maximum of 376 individual features" (Section 4.3)
    bins = {feature_bin(c) for c in cols}
    assert bins == set(BIN_IDS)
    # The FDD columns are screenwatch's, not the thesis's: they stay out of its bins.
    ods = [c for c in all_feature_columns_emitted() if ".ods." in c]
    assert len(ods) == 36 and all(feature_bin(c) is None for c in ods)


@pytest.mark.parametrize("col, bin_, motion, direction, kind, peak", [
    ("stop.pitch_R.peak2.mag", "stop.rbm.mag", "pitch", "z", "mag", 2),
    ("start.F2R_z.psd_rms", "start.sensor.rms_psd", "sensor", "z", "rms_psd", None),
    ("start.F1L_x.peak1.rms", "start.sensor.rms_peak", "sensor", "x", "rms_peak", 1),
    ("stop.yaw_F1.peak3.width", "stop.rbm.width", "yaw", "x", "width", 3),
    ("start.roll_F2.peak1.freq", "start.rbm.freq", "roll", "z", "freq", 1),
    ("steady.F2R.orbit_angle", "steady.orbit.angle", "orbit", "zx", "angle", None),
])
def test_parse_examples(col, bin_, motion, direction, kind, peak):
    p = parse_feature(col)
    assert (p.bin, p.motion, p.direction, p.kind, p.peak) == (bin_, motion, direction, kind, peak)


@pytest.mark.parametrize("col", ["preset", "dk", "ema.rbm1.freq", "steady.F2R_z.orbit_angle", "start.F2R_z.peak.mag",
                                 "middle.F2R_z.psd_rms", "start.F9R_z.psd_rms", "stop.pitch_R.peak1.area"])
def test_non_features(col):
    assert try_parse(col) is None and feature_bin(col) is None
    with pytest.raises(ValueError, match=col.split(".")[0] if "." in col else "expected"):
        parse_feature(col)


def test_feature_columns_and_info():
    cols = ["preset", "start.F2R_z.psd_rms", "dk", "steady.F1L.orbit_length"]
    assert feature_columns(cols) == ["start.F2R_z.psd_rms", "steady.F1L.orbit_length"]
    info = feature_info(cols)
    assert list(info["bin"]) == ["start.sensor.rms_psd", "steady.orbit.length"]


def test_table_cells_cover_all_features():
    cells = set(table_cells())
    for c in all_feature_columns():
        p = parse_feature(c)
        assert (p.phase, p.motion, p.direction, p.kind) in cells
