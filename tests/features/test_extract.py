"""The per-measurement extractor: columns, bad data, tables, dictionary, config."""

import json

import numpy as np
import pandas as pd
import pytest
import yaml

from pipeline.features import (
    REASONS_COLUMN,
    FeatureConfig,
    data_dictionary,
    extract_features,
    extract_table,
    feature_columns,
    write_feature_table,
)
from pipeline.features.dictionary import psd_columns
from pipeline.features.synthetic import synthetic_test
from pipeline.paths import repo_root
from pipeline.names import CORNERS


@pytest.fixture(scope="module")
def clean():
    m = synthetic_test(30.0, seed=3)
    return m, extract_features(m)


def test_364_psd_and_12_orbit_columns(clean):
    _, r = clean
    psd = psd_columns()
    assert len(psd) == 364 and len(set(psd)) == 364
    assert "stop.pitch_R.peak2.mag" in psd and "start.F2R_z.psd_rms" in psd
    assert list(r.values) == feature_columns() and len(r.values) == 376 + 36   # + the coast FDD columns
    finite = [c for c, v in r.values.items() if np.isfinite(v)]
    assert all(np.isfinite(r.values[f"{p}.{s}.psd_rms"]) for p in ("start", "stop") for s in ("F1R_z", "yaw_F2"))
    assert all(np.isfinite(r.values[f"steady.{c}.orbit_length"]) for c in ("F1R", "F1L", "F2R", "F2L"))
    assert len(finite) > 250
    # Every NaN says why.
    assert all(r.reason(c) for c, v in r.values.items() if not np.isfinite(v))


def test_synthetic_modes_found(clean):
    _, r = clean
    freqs = [r.values[f"stop.F1R_z.peak{k}.freq"] for k in (1, 2, 3)]
    np.testing.assert_allclose(freqs, [5.5, 8.5, 11.5], rtol=0.05)


def test_flagged_channel_gives_nan_with_reason(clean):
    m0, r0 = clean
    m = synthetic_test(30.0, seed=3)
    m.flag("saturated", "F2R_z", 20.0, 20.5)  # inside the stop phase
    m.flag("masked", "F1L_x", 10.0, 10.1)  # inside the steady phase
    r = extract_features(m)
    for sig in ("F2R_z", "pitch_R", "roll_F2"):  # the channel and the motions built from it
        cols = [c for c in r.values if c.startswith(f"stop.{sig}.")]
        assert len(cols) == 13 and all(np.isnan(r.values[c]) for c in cols)
        assert "F2R_z saturated in 20-20.5 s" in r.reason(f"stop.{sig}.psd_rms")
    assert r.values["start.F2R_z.psd_rms"] == pytest.approx(r0.values["start.F2R_z.psd_rms"])
    assert np.isfinite(r.values["stop.F1R_z.psd_rms"]) and np.isfinite(r.values["stop.pitch_L.psd_rms"])
    assert np.isnan(r.values["steady.F1L.orbit_angle"]) and "masked" in r.reason("steady.F1L.orbit_angle")
    assert np.isfinite(r.values["steady.F2R.orbit_angle"])


def test_non_finite_and_missing_channels():
    m = synthetic_test(30.0, seed=4)
    m.data.loc[3000:3010, "F1R_x"] = np.nan  # inside the start phase
    m.data = m.data.drop(columns=["F2L_x"])
    r = extract_features(m)
    assert np.isnan(r.values["start.F1R_x.peak1.freq"]) and "non-finite" in r.reason("start.F1R_x.peak1.freq")
    assert np.isnan(r.values["start.yaw_F1.psd_rms"])
    assert np.isfinite(r.values["stop.F1R_x.psd_rms"])
    assert "missing" in r.reason("stop.yaw_F2.psd_rms") and "missing" in r.reason("steady.F2L.orbit_width")


def test_no_speed_channel_and_wrong_rate():
    m = synthetic_test(30.0)
    m.data = m.data.drop(columns=["rpm_L", "rpm_R"])
    r = extract_features(m)
    assert all(np.isnan(v) for v in r.values.values())
    assert "speed" in r.reason("stop.F1R_z.peak1.freq")
    m2 = synthetic_test(30.0)
    m2.fs = 1000.0
    with pytest.raises(ValueError, match="1000 Hz"):
        extract_features(m2)


def test_one_rpm_channel_is_enough(clean):
    _, r0 = clean
    m = synthetic_test(30.0, seed=3)
    m.data = m.data.drop(columns=["rpm_R"])
    r = extract_features(m)
    assert r.values["stop.F1R_z.peak1.freq"] == pytest.approx(r0.values["stop.F1R_z.peak1.freq"], abs=0.3)


def test_table_parquet_and_dictionary(tmp_path):
    ms = [synthetic_test(30.0, seed=s, meta={"labels": {"fault_corner": "F2R", "dk_F2R": -0.1}, "config": 3})
          for s in (0, 1)]
    bad = synthetic_test(30.0, seed=2)
    bad.fs = 600.0  # fails: the batch goes on and records it
    df = extract_table([*ms, bad], ids=["a", "b", "c"])
    assert len(df) == 3 and list(df["id"]) == ["a", "b", "c"]
    assert {"fault_corner", "dk_F2R", "config", "source"} <= set(df.columns)
    feats = feature_columns()
    assert [c for c in df.columns if c in set(feats)] == feats
    assert df.loc[2, feats].isna().all() and "600 Hz" in json.loads(df.loc[2, REASONS_COLUMN])["*"]
    path = write_feature_table(df, tmp_path / "features" / "sim.parquet")
    back = pd.read_parquet(path)
    pd.testing.assert_frame_equal(back, df)
    dd = data_dictionary(ema=False)
    assert list(dd["name"]) == feats
    units = dict(zip(dd["name"], dd["unit"]))
    assert units["stop.pitch_R.peak2.mag"] == "mm²/Hz" and units["start.F2R_z.psd_rms"] == "mm"
    assert units["steady.F2R.orbit_angle"] == "deg" and units["start.F1R_z.peak1.width"] == "Hz"
    assert dd["description"].str.len().min() > 20


def test_config_file_is_the_default_recipe():
    d = yaml.safe_load((repo_root() / "conf" / "features" / "default.yaml").read_text())
    cfg = FeatureConfig.from_dict(d)
    assert cfg == FeatureConfig()
    assert cfg.to_dict() == d
    w = cfg.welch
    assert (w.window, w.nperseg, w.noverlap, w.nfft, w.scaling) == ("hann", 2048, 1536, 8192, "density")
    assert cfg.peaks.rms_band == (1.5, 20.0) and cfg.orbit.band == (12.0, 20.0) and cfg.min_rpm == 200.0
    assert FeatureConfig.from_dict({"welch": {"nperseg": 1024}}).welch.nperseg == 1024
    with pytest.raises(ValueError, match="unknown key"):
        FeatureConfig.from_dict({"welch": {"npreseg": 1024}})


def test_plot_png(tmp_path, monkeypatch):
    """The picture says what the features say: a channel saturated in the stop phase blanks every
    stop panel that reads it (F2R_z, and pitch_R and roll_F2, its differences) with the reason,
    while the panels that do not read it keep their PSD and one marker pair per kept peak."""
    import matplotlib.pyplot as plt

    from pipeline.features import plots

    made = []

    class Recording:
        def __getattr__(self, name):
            return getattr(plt, name)

        def figure(self, *args, **kwargs):
            made.append(plt.figure(*args, **kwargs))
            return made[-1]

    monkeypatch.setattr(plots, "pyplot", Recording)
    m = synthetic_test(30.0)
    m.flag("saturated", "F2R_z", 20.0, 20.5)
    p = plots.plot_test(m, tmp_path / "t.png")
    assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    panels = {ax.get_title(): ax for ax in made[0].axes}
    assert set(panels) == {f"{ph}.{s}" for ph in ("start", "stop") for s in ("F1R_z", "F2R_z", "pitch_R", "roll_F2")} \
        | {f"steady.{c}" for c in CORNERS}
    for sig in ("F2R_z", "pitch_R", "roll_F2"):
        ax = panels[f"stop.{sig}"]
        assert not ax.lines and [t.get_text() for t in ax.texts] == ["F2R_z saturated in 20-20.5 s inside the phase"]
    for title in ("start.F1R_z", "start.F2R_z", "stop.F1R_z", "start.pitch_R"):
        ax = panels[title]
        peaks = [t.get_text() for t in ax.texts]
        assert len(ax.lines) == 1 and peaks and peaks == [f"peak{k + 1}" for k in range(len(peaks))]
        assert len(ax.collections) == 2 * len(peaks)          # prominence and half-power width of each
    assert all(len(panels[f"steady.{c}"].lines) == 1 for c in CORNERS)
