"""The nuisance split: hand-computed scores, scenarios kept whole, a learnable toy scored on the far side,
the configured ranges, and the errors."""

import numpy as np
import pandas as pd
import pytest

from pipeline.learn.shift import fit_split, nuisance_score, score_split, split_masks, training_ranges
from pipeline.names import FAULT_CLASSES


def _toy(n_groups=90, repeats=3, seed=0):
    """Six classes as Gaussian blobs in 10-D; each scenario (group) has one class and one
    draw of the three nuisances, shared by its repeats."""
    rng = np.random.default_rng(seed)
    centres = rng.normal(0.0, 3.0, size=(len(FAULT_CLASSES), 10))
    group = np.repeat(np.arange(n_groups), repeats)
    cls = group % len(FAULT_CLASSES)
    X = centres[cls] + rng.normal(0.0, 1.5, size=(len(group), 10))
    nuis = rng.uniform(size=(n_groups, 3))[group]
    t = pd.DataFrame(X, columns=[f"steady.sig{i}.feat" for i in range(10)])
    return t.assign(fault_corner=np.asarray(FAULT_CLASSES, dtype=object)[cls], group=group,
                    mass_change=0.15 * nuis[:, 0], iso_temp_c=10 + 30 * nuis[:, 1], motor_temp_c=10 + 30 * nuis[:, 2])


def test_scores_by_hand_and_the_split_keeps_scenarios_whole():
    t = pd.DataFrame({
        "group": [0, 0, 1, 1, 2],
        "mass_change": [0.0, 0.0, 0.15, 0.15, 0.075],
        "iso_temp_c": [10.0, 10.0, 40.0, 40.0, 25.0],
        "motor_temp_c": [40.0, 40.0, 40.0, 40.0, 25.0],
    })
    # (0 + 0 + 1) / 3, (1 + 1 + 1) / 3, (0.5 + 0.5 + 0.5) / 3
    np.testing.assert_allclose(nuisance_score(t), [1 / 3, 1 / 3, 1.0, 1.0, 0.5])
    fit, far = split_masks(t)
    assert fit.tolist() == [True, True, False, False, True]
    assert far.tolist() == [False, False, True, True, False]
    # repeats share their nuisances, so a scenario never lies on both sides
    assert not set(t.group[fit]) & set(t.group[far])


def test_errors_name_the_problem():
    t = pd.DataFrame({"mass_change": [0.0], "iso_temp_c": [10.0]})
    with pytest.raises(ValueError, match=r"needs columns \['motor_temp_c'\]"):
        nuisance_score(t)
    with pytest.raises(ValueError, match="range of 'mass_change' must rise"):
        nuisance_score(t, {"mass_change": (0.15, 0.0)})
    with pytest.raises(ValueError, match="fit_max .* must lie below score_min"):
        split_masks(t.assign(motor_temp_c=10.0), fit_max=0.8, score_min=0.75)


def test_a_learnable_toy_scores_high_beyond_its_fit_range():
    rng = np.random.default_rng(1)
    t = _toy()
    n = len(t)
    model = {"name": "hgb", "estimator": {"_target_": "pipeline.learn.gbt.make_hgb", "physics": None,
                                          "contrasts": False, "max_iter": 50}, "search": {"enabled": False}}
    res = score_split(model, t, fit_max=0.6, score_min=0.6 + 1e-9)
    assert res["fit_rows"] == res["split_rows"] and res["split_rows"] + res["score_rows"] == n
    assert res["macro_f1"] > 0.8 and res["accuracy"] > 0.8
    shuffled = t.assign(fault_corner=rng.permutation(t["fault_corner"].to_numpy()))
    assert score_split(model, shuffled, fit_max=0.6, score_min=0.6 + 1e-9)["macro_f1"] < 0.5


def test_fit_split_gives_the_far_rows_and_their_probabilities_in_a_chosen_order():
    t = _toy()
    model = {"name": "hgb", "estimator": {"_target_": "pipeline.learn.gbt.make_hgb", "physics": None,
                                          "contrasts": False, "max_iter": 20}, "search": {"enabled": False}}
    fit = fit_split(model, t, fit_max=0.6, score_min=0.6 + 1e-9)
    _, far = split_masks(t, 0.6, 0.6 + 1e-9)
    assert fit.far.index.tolist() == t.index[far].tolist() and fit.split_rows == int((~far).sum())
    order = list(reversed(FAULT_CLASSES))
    P = fit.predict_proba(order)
    assert P.shape == (len(fit.far), 6)
    np.testing.assert_allclose(P.sum(axis=1), 1.0)
    # the argmax of the reordered columns is the model's own prediction
    assert (np.asarray(order)[P.argmax(axis=1)] == fit.predict()).all()
    res = score_split(model, t, fit_max=0.6, score_min=0.6 + 1e-9)
    truth = fit.far["fault_corner"].to_numpy()
    assert res["accuracy"] == pytest.approx(float((fit.predict() == truth).mean()))


def test_fit_rows_are_the_rows_fitted_under_a_row_cap():
    t = _toy()
    model = {"name": "hgb", "max_train_rows": 60, "search": {"enabled": False},
             "estimator": {"_target_": "pipeline.learn.gbt.make_hgb", "physics": None, "contrasts": False,
                           "max_iter": 5}}
    res = score_split(model, t, fit_max=0.6, score_min=0.6 + 1e-9)
    fit_side, _ = split_masks(t, 0.6, 0.6 + 1e-9)
    assert res["split_rows"] == int(fit_side.sum()) > 60
    assert res["fit_rows"] == 60                 # twenty whole scenarios of three repeats


def test_the_default_ranges_are_the_configured_training_ranges():
    from pipeline.config import compose, to_dict
    from pipeline.learn.shift import NUISANCE_RANGES

    assert training_ranges(to_dict(compose([]))["scenarios"]) == NUISANCE_RANGES


def test_an_empty_side_is_refused():
    t = _toy(n_groups=12)
    model = {"name": "hgb", "estimator": {"_target_": "pipeline.learn.gbt.make_hgb", "physics": None,
                                          "contrasts": False, "max_iter": 5}, "search": {"enabled": False}}
    with pytest.raises(ValueError, match=r"leaves \d+ rows to fit and 0 to score"):
        score_split(model, t, fit_max=1.5, score_min=2.0)


def test_learning_curve_thins_the_fit_side_by_whole_scenarios_only():
    from pipeline.bench.learning_curve import thin_fit_side

    t = _toy()
    fit, far = split_masks(t)
    half = thin_fit_side(t, fit, 0.5, seed=3)
    fit2, far2 = split_masks(half)
    n_fit_groups = t.group[fit].nunique()
    assert half.group[fit2].nunique() == round(0.5 * n_fit_groups)
    # every kept scenario keeps all of its repeats, and the far side is untouched
    assert (half[fit2].groupby("group").size() == 3).all()
    pd.testing.assert_frame_equal(half[far2].reset_index(drop=True), t[far].reset_index(drop=True))
    assert thin_fit_side(t, fit, 1.0, seed=3) is t
    with pytest.raises(ValueError, match=r"fraction must lie in \(0, 1\]"):
        thin_fit_side(t, fit, 0.0, seed=3)
