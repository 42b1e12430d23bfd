"""Ranking by the combined criteria, bin ranking, and the model-based ranking."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pipeline.sensitivity.study import model_ranking, rank_bins, ranking, selection_table, simulation_study

from conftest import LIN, NOISE, QUAD, sim_table


def test_ranking_order_and_scores_on_known_case(known_sim):
    feats = simulation_study(known_sim).features
    r = ranking(feats).set_index("feature")
    assert list(ranking(feats)["feature"]) == [LIN, QUAD, NOISE]
    # LIN: mag pct-rank 2/3 (QUAD changes more), |γ| = 1, sens pct-rank 1  → (2/3 + 1 + 1) / 3
    assert r.at[LIN, "score"] == pytest.approx((2 / 3 + 1 + 1) / 3)
    # QUAD: mag 1, |γ| = 0, sens 2/3
    assert r.at[QUAD, "score"] == pytest.approx((1 + 0 + 2 / 3) / 3)
    assert r.at[NOISE, "mag_score"] == pytest.approx(1 / 3) and r.at[NOISE, "sens_score"] == pytest.approx(1 / 3)
    assert r.at[LIN, "rank"] == 1


def test_ranking_weights():
    feats = simulation_study(sim_table()).features
    only_mag = ranking(feats, {"magnitude": 1, "correlation": 0, "sensitivity": 0})
    assert only_mag["feature"].iloc[0] == QUAD
    only_corr = ranking(feats, {"magnitude": 0, "correlation": 2, "sensitivity": 0})
    assert only_corr["feature"].iloc[0] == LIN and only_corr["score"].iloc[0] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="unknown criteria"):
        ranking(feats, {"magic": 1})


def test_ranking_averages_over_cases_and_nan_scores_zero():
    t = sim_table(presets=("resatec_new", "coil_d20"), sweeps=("all", "F2R"))
    feats = simulation_study(t).features
    r = ranking(feats)
    assert (r["n_cases"] == 4).all()
    f2 = feats.copy()
    f2.loc[f2["feature"] == LIN, ["avg_abs_pct", "corr", "sens_abs"]] = np.nan
    assert ranking(f2).set_index("feature").at[LIN, "score"] == 0.0


def test_rank_bins_all_23_empty_last(known_sim):
    b = rank_bins(ranking(simulation_study(known_sim).features))
    assert len(b) == 23
    assert b["bin"].iloc[0] == "start.sensor.rms_psd" and b["n_features"].iloc[0] == 3
    assert (b.iloc[1:]["flag"] == "empty_bin").all() and b.iloc[1:]["score"].isna().all()


def _training(seed=0, n_groups=6, per=30):
    rng = np.random.default_rng(seed)
    labels = np.array(["none", "F1R", "F2R"])
    rows = []
    for g in range(n_groups):
        for i in range(per):
            y = labels[i % 3]
            code = {"none": 0.0, "F1R": 1.0, "F2R": 2.0}[y]
            rows.append({"fault_corner": y, "group": g,
                         "start.F2R_z.psd_rms": code + rng.normal(0, 0.2),
                         "stop.F1R_z.psd_rms": (code == 1) * 2.0 + rng.normal(0, 0.2),
                         "start.F1L_z.psd_rms": rng.normal(),
                         "stop.F2L_x.psd_rms": rng.normal(),
                         "steady.F2R.orbit_angle": rng.normal(),
                         "start.pitch_L.peak1.mag": np.nan})           # all-NaN column
    return pd.DataFrame(rows)


def test_model_ranking_finds_informative_features():
    t = _training()
    m = model_ranking(t, n_repeats=3, seed=0)
    top2 = set(m["feature"].iloc[:2])
    assert top2 == {"start.F2R_z.psd_rms", "stop.F1R_z.psd_rms"}
    nan_row = m.set_index("feature").loc["start.pitch_L.peak1.mag"]
    assert nan_row["flag"] == "nan_value" and np.isnan(nan_row["mi"])
    assert m["feature"].iloc[-1] == "start.pitch_L.peak1.mag"
    m2 = model_ranking(t, n_repeats=3, seed=0)
    pd.testing.assert_frame_equal(m, m2)                      # seeded → reproducible


def test_model_ranking_closed_form_matches_sklearn():
    """The fast linear permutation importance equals sklearn's on the same pipeline."""
    from sklearn.impute import SimpleImputer
    from sklearn.linear_model import LogisticRegression
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    t = _training(seed=1).drop(columns=["start.pitch_L.peak1.mag"])
    est = make_pipeline(SimpleImputer(strategy="median"), StandardScaler(), LogisticRegression(max_iter=1000))
    fast = model_ranking(t, n_repeats=5, seed=0).set_index("feature")
    slow = model_ranking(t, n_repeats=5, seed=0, estimator=est).set_index("feature")
    # permutations differ (different RNG streams) → compare the means loosely, the order of the top two exactly
    assert set(fast.index[:2]) == set(slow.index[:2])
    np.testing.assert_allclose(fast["perm_mean"], slow.loc[fast.index, "perm_mean"], atol=0.08)


def test_model_ranking_without_groups_and_selection_table(known_sim):
    t = _training().drop(columns=["group"])
    m = model_ranking(t, group="group", n_repeats=2)
    r = ranking(simulation_study(known_sim).features)
    sel = selection_table(r, m)
    assert set(sel["feature"]) == set(r["feature"]) | set(m["feature"])
    assert list(sel["combined_rank"]) == list(range(1, len(sel) + 1))
    assert selection_table(r, None)["model_rank"].isna().all()


def test_sources_weigh_equally():
    from pipeline.sensitivity.study import criterion_scores

    sim = simulation_study(sim_table(sweeps=("all", "F1R", "F2R"))).features
    camp = sim[sim["fault"] == "all"].assign(case="campaign/x", fault="all")
    camp.loc[camp["feature"] == NOISE, "corr"] = 1.0
    both = pd.concat([sim, camp], ignore_index=True)
    sc = criterion_scores(both)
    r = ranking(both).set_index("feature")
    for f in (LIN, QUAD, NOISE):
        s_sim = sc[(sc["feature"] == f) & sc["case"].str.startswith("sim/")]["score"].mean()
        s_camp = sc[(sc["feature"] == f) & (sc["case"] == "campaign/x")]["score"].iloc[0]
        assert r.at[f, "score"] == pytest.approx((s_sim + s_camp) / 2)
        assert r.at[f, "score_sim"] == pytest.approx(s_sim) and r.at[f, "score_campaign"] == pytest.approx(s_camp)
