"""Stated rules: zero/NaN baselines, missing repetitions, empty bins, peak alignment."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pipeline.sensitivity import metrics as M
from pipeline.sensitivity.study import campaign_study, cold_vs_hot, simulation_study

from conftest import DK_SWEEP, campaign_table, sim_table


def _no_inf(df: pd.DataFrame) -> None:
    num = df.select_dtypes(include=[np.number])
    assert not np.isinf(num.to_numpy(dtype=float)).any()


def test_percent_difference_rules():
    pct, flags = M.percent_difference([1.0, 2.0, np.nan, 5.0, -3.0], [0.0, np.nan, 1.0, 1e-15, -2.0])
    assert np.isnan(pct[:4]).all()
    assert list(flags[:4]) == [M.ZERO_BASELINE, M.NAN_BASELINE, M.NAN_VALUE, M.ZERO_BASELINE]
    assert pct[4] == pytest.approx(-50.0)          # |baseline| denominator: sign follows Δf
    assert flags[4] == M.OK
    r = M.avg_abs_pct_diff([1.0, 2.0], 0.0)
    assert np.isnan(r.value) and r.n == 0 and r.flag == M.ZERO_BASELINE
    assert M.avg_abs_pct_diff([1.0, 3.0], 2.0, atol=0.1) == (50.0, 2, M.OK)


def test_zero_and_nan_baselines_in_study():
    zero = "stop.F2R_z.psd_rms"
    nanb = "stop.pitch_R.psd_rms"
    t = sim_table(extra={zero: (0.0, 0.1 * DK_SWEEP), nanb: (np.nan, 1 + DK_SWEEP)})
    res = simulation_study(t)
    f = res.features.set_index("feature")
    assert np.isnan(f.at[zero, "avg_abs_pct"]) and f.at[zero, "flag"] == M.ZERO_BASELINE
    # Δf is still defined: Eq. 35 and Eq. 36 work without a percentage
    assert f.at[zero, "corr"] == pytest.approx(1.0)
    assert f.at[zero, "sens_abs"] == pytest.approx(0.1 / 100)
    assert np.isnan(f.at[nanb, "avg_abs_pct"]) and np.isnan(f.at[nanb, "sens_abs"])
    assert f.at[nanb, "flag"] == M.NAN_BASELINE
    b = res.bins.set_index("bin")
    assert b.at["stop.sensor.rms_psd", "flag"] == M.ZERO_BASELINE
    assert np.isnan(b.at["stop.sensor.rms_psd", "avg_abs_pct"]) and b.at["stop.sensor.rms_psd", "n_sens"] == 10
    assert b.at["stop.rbm.rms_psd", "flag"] == M.NAN_BASELINE
    for df in (res.points, res.features, res.bins, res.cells):
        _no_inf(df)


def test_no_baseline_is_an_issue_not_silence():
    t = sim_table()
    t = t[t["sweep"] != "baseline"]
    res = simulation_study(t)
    assert res.features.empty
    assert list(res.issues["reason"]) == [M.NO_BASELINE]


def test_bin_with_no_features_is_flagged(known_sim):
    res = simulation_study(known_sim)
    assert set(res.bins["bin"]) == set(__import__("pipeline.sensitivity.bins", fromlist=["BIN_IDS"]).BIN_IDS)
    empty = res.bins[res.bins["n_features"] == 0]
    assert len(empty) == 22 and (empty["flag"] == M.EMPTY_BIN).all()
    assert empty[["avg_abs_pct", "corr", "sens_abs"]].isna().all().all()


def test_peak_misalignment_is_not_compared():
    f = "start.F2R_z.peak1.freq"
    m = "start.F2R_z.peak1.mag"
    freqs = 5.0 * (1 + 0.2 * DK_SWEEP)
    freqs[-1] = 12.0                                   # peak jumped to another band at +25 %
    t = sim_table(extra={f: (5.0, freqs), m: (1.0, 1 + DK_SWEEP)})
    res = simulation_study(t, peak_align_tol=0.4)
    p = res.points[(res.points["dk_pct"] == 25.0) & res.points["feature"].isin([f, m])]
    assert (p["flag"] == M.PEAK_MISALIGNED).all() and p["pct"].isna().all()
    feat = res.features.set_index("feature")
    assert feat.at[m, "n_pct"] == 9
    assert simulation_study(t, peak_align_tol=None).features.set_index("feature").at[m, "n_pct"] == 10


# --------------------------------------------------------------------------- campaign

COL = "steady.F2R.orbit_width"


def test_campaign_known_answer_min_mean_median_max():
    base = [1.0, 2.0, 3.0, 4.0, 5.0]                   # min 1, mean 3, median 3, max 5
    t = campaign_table({COL: {2: base, 1: [v + 1.0 for v in base]},
                        "steady.F2R.orbit_length": {2: base, 1: [v - 1.0 for v in base]}})
    res = campaign_study(t, [(1, 2)])                  # +10 % stiffness, all isolators
    f = res.features.set_index("feature")
    assert f.at[COL, "avg_abs_pct"] == pytest.approx(np.mean([100, 100 / 3, 100 / 3, 20]))
    assert f.at[COL, "corr_pct"] == pytest.approx(100.0)
    assert f.at["steady.F2R.orbit_length", "corr_pct"] == pytest.approx(-100.0)
    assert f.at[COL, "sens_abs"] == pytest.approx(1.0 / 10.0)
    assert f.at[COL, "sens_signed"] == pytest.approx(0.1)
    assert f.at[COL, "dk"] == pytest.approx(0.10) and f.at[COL, "fault"] == "all"
    pts = res.points[res.points["feature"] == COL].set_index("point")
    assert list(pts.index) == ["min", "mean", "median", "max"]
    np.testing.assert_allclose(pts["baseline"], [1, 3, 3, 5])


def test_sign_agreement_mixed_and_zero():
    a, fl = M.sign_agreement([0.3, 0.1, -0.2, 0.0], 0.1)
    np.testing.assert_array_equal(a, [1, 1, -1, 0])
    assert fl[3] == M.NO_CHANGE
    assert M.correlation_percentage(a).value == pytest.approx(25.0)
    a, fl = M.sign_agreement([0.3, np.nan], -0.22)
    assert a[0] == -1 and np.isnan(a[1]) and fl[1] == M.NAN_VALUE


def test_missing_repetitions_rule():
    base = [1.0, 2.0, 3.0, 4.0, 5.0]
    three = [2.0, np.nan, 4.0, np.nan, 6.0]            # 3 of 5 present: allowed
    two = [2.0, np.nan, np.nan, np.nan, 6.0]           # 2 of 5: too few
    t = campaign_table({COL: {2: base, 1: three}, "steady.F1R.orbit_width": {2: base, 1: two}})
    res = campaign_study(t, [(1, 2)], min_repetitions=3)
    f = res.features.set_index("feature")
    assert f.at[COL, "n_rep_a"] == 3 and f.at[COL, "flag"] == ""
    # stats of [2, 4, 6]: min 2 mean 4 median 4 max 6 against 1 3 3 5
    assert f.at[COL, "sens_abs"] == pytest.approx(0.1)
    g = "steady.F1R.orbit_width"
    assert f.at[g, "flag"] == M.TOO_FEW_REPETITIONS and np.isnan(f.at[g, "avg_abs_pct"])
    assert np.isnan(f.at[g, "corr"]) and np.isnan(f.at[g, "sens_abs"])
    # a repetition missing as a whole row is the same as a NaN
    t2 = t[~((t["config"] == 1) & t["repetition"].isin([2, 4]))]
    f2 = campaign_study(t2, [(1, 2)]).features.set_index("feature")
    assert f2.at[COL, "sens_abs"] == pytest.approx(0.1)
    _no_inf(res.features)


def test_missing_configuration_is_an_issue():
    t = campaign_table({COL: {2: [1.0, 2.0, 3.0]}})
    res = campaign_study(t, [(1, 2)])
    assert res.features.empty and list(res.issues["reason"]) == ["missing_config"]


def test_repetition_stats_matches_vectorised():
    from pipeline.sensitivity.study import _rep_stats

    v = [3.0, np.nan, 1.0, 2.0]
    s, n, flag = M.repetition_stats(v)
    np.testing.assert_allclose(s, [1, 2, 2, 3])
    assert n == 3 and flag == M.OK == ""
    assert M.repetition_stats(v, min_repetitions=4)[2] == M.TOO_FEW_REPETITIONS
    # the study's vectorised form gives the same, column by column, NaNs and too-few included
    stats = ("min", "mean", "median", "max")
    mat = np.array([[3.0, 5.0, np.nan], [np.nan, 1.0, np.nan], [1.0, 7.0, 4.0], [2.0, np.nan, np.nan]])
    out, counts = _rep_stats(mat, stats, 2)
    assert counts.tolist() == [3, 3, 1]
    for j in range(mat.shape[1]):
        np.testing.assert_allclose(out[:, j], M.repetition_stats(mat[:, j], stats, min_repetitions=2)[0])
    np.testing.assert_allclose(out[:, 1], [1, 13 / 3, 5, 7])
    assert np.isnan(out[:, 2]).all()                         # one repetition, two needed


def test_comparisons_pooled_like_table_11():
    base = [1.0, 2.0, 3.0, 4.0, 5.0]
    t = campaign_table({COL: {2: base, 1: [v + 1 for v in base], 5: base, 4: [v - 1 for v in base]}})
    res = campaign_study(t, [(1, 2), (4, 5)])
    pooled = res.bins[res.bins["pooled"] & (res.bins["bin"] == "steady.orbit.width")]
    assert len(pooled) == 1
    row = pooled.iloc[0]
    assert row["comparison"] == "1vs2+4vs5" and row["fault"] == "all"
    # 1vs2: Δ=+1, Δk=+10 % → agree; 4vs5: Δ=−1, Δk=−22 % → agree
    assert row["corr_pct"] == pytest.approx(100.0)
    assert row["sens_abs"] == pytest.approx(np.mean([0.1, 1 / 22]))


def test_comparison_spec_validation():
    from pipeline.sensitivity.study import normalise_comparisons

    assert normalise_comparisons([(7, 5)])[0]["dk"] == pytest.approx(-0.22)
    assert normalise_comparisons([(8, 9, 0.05, "all")])[0]["fault"] == "all"
    with pytest.raises(ValueError, match="no stiffness change known"):
        normalise_comparisons([(8, 9)])


def test_cold_vs_hot_known_answer():
    cold = [1.0, 2.0, 3.0, 4.0, 5.0]
    t = pd.concat([campaign_table({COL: {2: cold, 5: cold}}, conditions=("cold",)),
                   campaign_table({COL: {2: [1.1 * v for v in cold], 5: [0.9 * v for v in cold]}},
                                  conditions=("hot",))], ignore_index=True)
    res = cold_vs_hot(t)
    f = res.features.set_index(["config", "feature"])
    assert f.loc[("2", COL), "avg_abs_pct"] == pytest.approx(10.0)
    assert f.loc[("5", COL), "avg_abs_pct"] == pytest.approx(10.0)
    assert np.isnan(f.loc[("2", COL), "corr"])
    pooled = res.bins[(res.bins["config"] == "all") & (res.bins["bin"] == "steady.orbit.width")]
    assert pooled["avg_abs_pct"].iloc[0] == pytest.approx(10.0)
