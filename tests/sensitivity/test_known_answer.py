"""The issue's known-answer case: linear in Δk, Δk², noise — every metric asserted."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.sensitivity import metrics as M
from pipeline.sensitivity.study import simulation_study

from conftest import DK_SWEEP, LIN, NOISE, QUAD, sim_table

K = 100.0 * DK_SWEEP          # % fault
MEAN_ABS_K = 15.0             # mean |Δk| over ±5 … ±25 %


def _row(res, feature, fault="all"):
    f = res.features
    r = f[(f["feature"] == feature) & (f["fault"] == fault)]
    assert len(r) == 1
    return r.iloc[0]


def test_linear_feature_metrics(known_sim):
    r = _row(simulation_study(known_sim), LIN)
    assert r["corr"] == pytest.approx(1.0, abs=1e-12)
    assert r["corr_pct"] == pytest.approx(100.0, abs=1e-10)
    assert r["avg_abs_pct"] == pytest.approx(100 * 0.2 * MEAN_ABS_K / 10.0)        # 30 %
    assert r["sens_abs"] == pytest.approx(0.2)
    assert r["sens_signed"] == pytest.approx(0.2)
    assert r["n_pct"] == 10 and r["n_corr"] == 11        # Eq. 35 includes the baseline point
    assert r["flag"] == ""


def test_linear_feature_constant_sensitivity_per_point(known_sim):
    res = simulation_study(known_sim)
    p = res.points[(res.points["feature"] == LIN) & res.points["in_fault"]]
    np.testing.assert_allclose(p["sens"].abs(), 0.2, rtol=1e-12)
    np.testing.assert_allclose(p["sens"] * np.sign(p["dk_pct"]), 0.2, rtol=1e-12)


def test_quadratic_feature_uncorrelated_on_symmetric_sweep(known_sim):
    r = _row(simulation_study(known_sim), QUAD)
    assert r["corr"] == pytest.approx(0.0, abs=1e-12)
    assert r["avg_abs_pct"] == pytest.approx(100 * 0.01 * np.mean(K**2) / 4.0)     # 68.75 %
    assert r["avg_abs_pct"] == pytest.approx(68.75)
    assert r["sens_abs"] == pytest.approx(0.01 * MEAN_ABS_K)                        # 0.15 per %
    assert r["sens_signed"] == pytest.approx(0.0, abs=1e-12)


def test_noise_feature_small_correlation(known_sim):
    r = _row(simulation_study(known_sim), NOISE)
    x = np.concatenate([[0.0], known_sim.loc[known_sim["sweep"] == "all", NOISE].to_numpy() - 2.0])
    y = np.concatenate([[0.0], K])
    assert r["corr"] == pytest.approx(np.corrcoef(x, y)[0, 1], abs=1e-12)
    assert abs(r["corr"]) < 0.5
    assert r["avg_abs_pct"] < 1.5          # σ = 0.5 % of the baseline


def test_bin_values_pool_features(known_sim):
    res = simulation_study(known_sim)
    b = res.bins.set_index("bin")
    # the three features are all start sensor PSD RMS
    row = b.loc["start.sensor.rms_psd"]
    n = simulation_study(known_sim).features
    assert row["n_features"] == 3 and row["n_pct"] == 30
    assert row["avg_abs_pct"] == pytest.approx(n["avg_abs_pct"].mean())     # equal counts → same as pooled
    assert row["corr"] == pytest.approx(n["corr"].mean())
    assert row["sens_abs"] == pytest.approx(n["sens_abs"].mean())
    assert len(res.bins) == 23
    assert (b.drop(index="start.sensor.rms_psd")["flag"] == M.EMPTY_BIN).all()
    assert b.drop(index="start.sensor.rms_psd")["avg_abs_pct"].isna().all()


def test_eq35_matches_pearson_and_edge_rules():
    rng = np.random.default_rng(3)
    x, y = rng.normal(size=20), rng.normal(size=20)
    assert M.normalised_xcorr(x, y).value == pytest.approx(np.corrcoef(x, y)[0, 1], abs=1e-12)
    assert M.normalised_xcorr([1, 1, 1, 1], [1, 2, 3, 4]).flag == M.CONSTANT_SERIES
    assert M.normalised_xcorr([1, 2], [1, 2]).flag == M.TOO_FEW_POINTS
    r = M.normalised_xcorr([1, np.nan, 3, 4], [1, 2, 3, 5])
    assert r.n == 3 and np.isfinite(r.value)


def test_sensitivity_is_per_percent_fault():
    s, f = M.sensitivity_ratio([0.5, -0.5, 0.0], [10.0, -10.0, 0.0])
    np.testing.assert_allclose(s[:2], [0.05, -0.05])
    assert np.isnan(s[2]) and f[2] == M.ZERO_FAULT
    a, sg = M.mean_sensitivity([1.0, -1.0], [10.0, -10.0])
    assert a.value == pytest.approx(0.1) and sg.value == pytest.approx(0.1)


def test_custom_sweep_without_baseline_point():
    t = sim_table()
    res = simulation_study(t, include_baseline_point=False)
    r = _row(res, LIN)
    assert r["n_corr"] == 10 and r["corr"] == pytest.approx(1.0)


from hypothesis import assume, given, settings, strategies as st  # noqa: E402
from hypothesis.extra.numpy import arrays  # noqa: E402


@settings(max_examples=60, deadline=None)
@given(arrays(float, 11, elements=st.floats(-1e3, 1e3)), st.floats(0.01, 100), st.floats(-100, 100))
def test_eq35_bounded_and_invariant_to_positive_affine(x, a, b):
    y = 100.0 * np.concatenate([[0.0], DK_SWEEP])
    if np.ptp(x) == 0:
        assert M.normalised_xcorr(x, y).flag == M.CONSTANT_SERIES
        return
    assume(np.ptp(x) > 1e-3)          # the affine check needs a spread well above round-off
    r = M.normalised_xcorr(x, y)
    if r.flag:
        assert np.isnan(r.value) and r.flag == M.CONSTANT_SERIES
        return
    assert -1.0 <= r.value <= 1.0
    assert M.normalised_xcorr(a * x + b, y).value == pytest.approx(r.value, abs=1e-6)
