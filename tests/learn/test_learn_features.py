import numpy as np
import pandas as pd
import pytest

from pipeline.learn.features import (
    check_feature_frame, feature_columns, nan_share, ranking_order, select_by_ranking,
    validate_training_table,
)
from pipeline.learn.select import RankedFeatureSelector


def test_feature_columns_are_dotted(toy):
    cols = feature_columns(toy)
    assert len(cols) == 20 and "fault_corner" not in cols and "dk_F1R" not in cols


def test_nan_share_counts_the_named_columns_present():
    t = pd.DataFrame({"a.x": [1.0, np.nan, np.nan], "b.x": [np.nan, np.nan, 2.0], "meta.y": [np.nan, 1.0, 1.0]},
                     index=[10, 11, 12])
    share = nan_share(t, ["a.x", "b.x", "absent.z"])           # meta.y is not named, absent.z not there
    assert share.index.tolist() == [10, 11, 12] and share.tolist() == [0.5, 1.0, 0.5]
    assert nan_share(t, ["absent.z"]).tolist() == [0.0, 0.0, 0.0]


def test_refuses_table_without_label(toy):
    with pytest.raises(ValueError, match="no label column 'fault_corner'"):
        validate_training_table(toy.drop(columns="fault_corner"))


def test_refuses_single_class(toy):
    one = toy.assign(fault_corner="none")
    with pytest.raises(ValueError, match="single class 'none'.*at least two classes"):
        validate_training_table(one)


def test_refuses_no_features_and_all_nan(toy):
    meta = toy[["fault_corner", "group"]]
    with pytest.raises(ValueError, match="no feature columns"):
        validate_training_table(meta)
    empty = toy.copy()
    empty[feature_columns(toy)] = np.nan
    with pytest.raises(ValueError, match="NaN in every row"):
        validate_training_table(empty)


def test_refuses_unlabelled_rows_and_unknown_labels(toy):
    bad = toy.copy()
    bad.loc[bad.index[0], "fault_corner"] = None
    with pytest.raises(ValueError, match="1 of .* rows have no 'fault_corner'"):
        validate_training_table(bad)
    bad = toy.assign(fault_corner=toy["fault_corner"].replace("F1R", "F9X"))
    with pytest.raises(ValueError, match="unknown 'fault_corner' labels \\['F9X'\\]"):
        validate_training_table(bad)


def test_all_nan_column_is_left_out_with_warning(toy):
    t = toy.copy()
    t["stop.dead.channel"] = np.nan
    with pytest.warns(UserWarning, match="stop.dead.channel"):
        cols = validate_training_table(t)
    assert "stop.dead.channel" not in cols and len(cols) == 20


def test_ranking_selection(features):
    ranking = pd.DataFrame({"feature": features[::-1] + ["absent.x.y"],
                            "score": np.arange(21.0), "rank": np.r_[np.arange(2, 22), 1]})
    assert ranking_order(ranking)[0] == "absent.x.y"
    assert select_by_ranking(features, ranking, 3) == features[::-1][:3]
    assert select_by_ranking(features, None, None) == features
    with pytest.warns(UserWarning, match="only 20 ranked"):
        assert len(select_by_ranking(features, ranking, 25)) == 20


def test_selector_ranking_and_fallback(toy, features):
    X, y = toy[features], toy["fault_corner"]
    sel = RankedFeatureSelector(ranking=features[5:8], k_features=2).fit(X)
    assert sel.selected_ == features[5:7]
    assert sel.transform(X).shape == (len(X), 2)
    fb = RankedFeatureSelector(k_features=4).fit(X, y)
    assert len(fb.selected_) == 4 and np.isnan(fb.transform(X)).any()


def test_selector_fallback_keeps_the_columns_that_separate_the_classes():
    """Without a ranking the F-test picks: only columns 7 and 12 carry the label, 12 the more."""
    rng = np.random.default_rng(3)
    y = np.repeat(["none", "F1R", "all"], 40)
    X = pd.DataFrame(rng.normal(size=(len(y), 15)), columns=[f"s.c{i}.x" for i in range(15)])
    step = pd.Series(y).map({"none": 0.0, "F1R": 1.0, "all": 2.0}).to_numpy()
    X["s.c7.x"] += 1.5 * step
    X["s.c12.x"] += 4.0 * step
    X.iloc[::9, 3] = np.nan   # a gappy noise column must not confuse the median-imputed F-test
    assert RankedFeatureSelector(k_features=2).fit(X, y).selected_ == ["s.c12.x", "s.c7.x"]


def test_selector_exclude_beats_ranking_and_always(toy, features):
    X = toy[features].assign(**{"input.mass_change": 0.0})
    dropped = features[5]
    sel = RankedFeatureSelector(ranking=features[4:8], k_features=2, exclude=(dropped, "input.")).fit(X)
    # the best-ranked survivors fill k; neither the excluded feature nor the `always` input is kept
    assert sel.selected_ == [features[4], features[6]]
    assert sel.transform(X).shape == (len(X), 2)
    fb = RankedFeatureSelector(k_features=None, exclude=dropped).fit(X, toy["fault_corner"])
    assert dropped not in fb.selected_ and len(fb.selected_) == len(features)   # 20 - 1 + input
    with pytest.raises(ValueError, match="leaves none of the 21 feature columns"):
        RankedFeatureSelector(exclude=("",)).fit(X)


def test_configured_mlp_never_sees_the_coast_shapes():
    import yaml

    from pipeline.learn.mlp import make_mlp
    from pipeline.paths import repo_root

    node = yaml.safe_load((repo_root() / "conf/model/mlp.yaml").read_text())["estimator"]
    assert node["exclude"] == ["coast.ods."]
    names = ["coast.ods.peak1.shape_F1R_z", "coast.ods.peak1.freq", "stop.dysinet.peak1.freq", "input.temp"]
    X = pd.DataFrame(np.random.default_rng(0).normal(size=(8, 4)), columns=names)
    sel = make_mlp(exclude=node["exclude"]).named_steps["select"].fit(X)
    assert sel.selected_ == ["stop.dysinet.peak1.freq", "input.temp"]


def test_check_feature_frame_names_missing(toy, features):
    with pytest.raises(ValueError, match="lacks 1 of the model's"):
        check_feature_frame(toy.drop(columns=features[0]), features)


def test_unscorable_counts_a_missing_model_feature_as_nan():
    from pipeline.stages.evaluate import unscorable

    t = pd.DataFrame({"a.x": [1.0, np.nan], "b.x": [1.0, 1.0], "input.t": [np.nan, np.nan]})
    # inputs come from the test card and do not count; c.x, absent, counts as NaN
    assert unscorable(t, ["a.x", "b.x", "input.t"], 0.4).tolist() == [False, True]
    assert unscorable(t, ["a.x", "b.x", "c.x", "input.t"], 0.4).tolist() == [False, True]
    assert unscorable(t, ["a.x", "b.x", "c.x"], 0.3).tolist() == [True, True]
