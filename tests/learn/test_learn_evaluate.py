import json

import numpy as np
import pytest

from pipeline.learn.evaluate import (
    accuracy_by_bins, align_proba, calibration_figure, confusion_figure, flat_metrics, metrics,
    plot_calibration, plot_confusion_matrix, rank_of_true_class, write_metrics_json,
)
from pipeline.names import FAULT_CLASSES
from pipeline.stages.evaluate import grouped_interval, per_state


def _fake(n=120, seed=0):
    rng = np.random.default_rng(seed)
    y = rng.choice(FAULT_CLASSES, size=n)
    logits = rng.normal(size=(n, 6))
    logits[np.arange(n), [FAULT_CLASSES.index(v) for v in y]] += 2.0
    P = np.exp(logits) / np.exp(logits).sum(1, keepdims=True)
    return y, np.asarray(FAULT_CLASSES)[P.argmax(1)], P


def test_metrics_dict_is_consistent_and_json_ready(tmp_path):
    y, pred, P = _fake()
    m = metrics(y, pred, P)
    assert m["accuracy"] == pytest.approx(np.mean(y == pred))
    cm = np.asarray(m["confusion_matrix"]["matrix"])
    assert cm.sum() == len(y) and np.trace(cm) == np.sum(y == pred)
    assert 0 <= m["macro_f1"] <= 1 and m["per_class"]["F2R"]["recall"] is not None
    assert m["top2_accuracy"] >= m["accuracy"] and m["mean_rank_true"] >= 1
    from sklearn.metrics import f1_score, log_loss, top_k_accuracy_score

    assert m["macro_f1"] == pytest.approx(f1_score(y, pred, average="macro"))
    order = np.argsort(FAULT_CLASSES)                       # sklearn wants its labels sorted
    labels, Ps = np.asarray(FAULT_CLASSES)[order], P[:, order]
    assert m["top2_accuracy"] == pytest.approx(top_k_accuracy_score(y, Ps, k=2, labels=labels))
    assert m["log_loss"] == pytest.approx(log_loss(y, Ps, labels=labels))
    path = write_metrics_json(m, tmp_path / "reports" / "metrics" / "m.json")
    assert json.loads(path.read_text())["n"] == len(y)
    flat = flat_metrics(m, prefix="holdout.")
    assert "holdout.recall.F2R" in flat and "holdout.accuracy" in flat


def test_probability_scores_on_a_hand_case():
    # three rows over the six classes: sure and right, sure and wrong, split 0.6 / 0.4 and right
    y = ["none", "F1R", "all"]
    P = np.zeros((3, 6))
    P[0, 0] = 1.0
    P[1, FAULT_CLASSES.index("F2L")] = 1.0
    P[2, FAULT_CLASSES.index("all")], P[2, FAULT_CLASSES.index("none")] = 0.6, 0.4
    pred = np.asarray(FAULT_CLASSES)[P.argmax(1)]
    m = metrics(y, pred, P)
    assert m["brier"] == pytest.approx((0 + 2 + (0.4 ** 2 + 0.4 ** 2)) / 3)
    assert m["mean_rank_true"] == pytest.approx((1 + 6 + 1) / 3)      # F1R ties four zeros: pessimistically last
    assert m["top2_accuracy"] == pytest.approx(2 / 3)
    # top-label ECE, 10 bins: confidence 1.0 holds rows 0 and 1 (accuracy 0.5), 0.6 holds row 2 (accuracy 1)
    assert m["ece"] == pytest.approx(2 / 3 * abs(0.5 - 1.0) + 1 / 3 * abs(1.0 - 0.6))


def test_metrics_with_absent_classes():
    y = ["none", "none", "F2R", "all"]
    pred = ["none", "F2R", "F2R", "all"]
    m = metrics(y, pred)
    assert m["per_class"]["F1L"]["recall"] is None and m["per_class"]["F1L"]["support"] == 0
    assert m["macro_f1"] == pytest.approx(np.mean([2 / 3, 2 / 3, 1.0]))
    # by hand: one healthy test read as F2R costs none its recall and F2R its precision, not the other way
    pc = m["per_class"]
    assert (pc["none"]["precision"], pc["none"]["recall"], pc["none"]["support"]) == (1.0, 0.5, 2)
    assert (pc["F2R"]["precision"], pc["F2R"]["recall"], pc["F2R"]["support"]) == (0.5, 1.0, 1)
    assert m["balanced_accuracy"] == pytest.approx((1 / 2 + 1 + 1) / 3) and m["accuracy"] == 0.75


def test_rank_of_true_class_and_align():
    P = np.array([[0.1, 0.7, 0.2], [0.5, 0.3, 0.2]])
    assert rank_of_true_class(["b", "c"], P, ["a", "b", "c"]).tolist() == [1, 3]
    A = align_proba(P, ["a", "b", "c"], ["c", "x", "a", "b"])
    np.testing.assert_allclose(A[0], [0.2, 0.0, 0.1, 0.7])


def test_per_state_averages_each_states_tests():
    classes = ["none", "F2R", "all"]
    # state 7: two tests lean F2R, one strongly none; the mean is F2R (0.5 against 0.4333)
    # state 3: one test only, read as it is
    P = [[0.2, 0.7, 0.1], [0.3, 0.6, 0.1], [0.8, 0.2, 0.0], [0.1, 0.1, 0.8]]
    truth, pred, mean = per_state(["F2R", "F2R", "F2R", "all"], P, [7, 7, 7, 3], classes)
    assert truth.tolist() == ["all", "F2R"] and pred.tolist() == ["all", "F2R"]
    np.testing.assert_allclose(mean, [[0.1, 0.1, 0.8], [1.3 / 3, 1.5 / 3, 0.2 / 3]])


def test_per_state_refuses_a_state_with_two_truths():
    with pytest.raises(ValueError, match=r"groups \[5\] mix truths"):
        per_state(["none", "F1R"], [[1, 0], [0, 1]], [5, 5], ["none", "F1R"])
    with pytest.raises(ValueError, match="shape"):
        per_state(["none"], [[1, 0, 0]], [5], ["none", "F1R"])


def test_confusion_figure_shows_the_counts_and_shares_of_a_hand_case():
    import matplotlib.pyplot as plt

    y = ["none"] * 4 + ["F1R"] * 2 + ["all"]
    pred = ["none", "none", "none", "F1R", "F1R", "none", "all"]
    fig = confusion_figure(y, pred, title="hand case")
    ax = fig.axes[0]
    cells = {(round(t.get_position()[1]), round(t.get_position()[0])): t.get_text() for t in ax.texts}
    # (row = truth, column = prediction) in FAULT_CLASSES order: none 0, F1R 1, all 5
    assert cells[(0, 0)] == "3\n75%" and cells[(0, 1)] == "1\n25%"
    assert cells[(1, 0)] == "1\n50%" and cells[(1, 1)] == "1\n50%" and cells[(5, 5)] == "1\n100%"
    assert (2, 2) not in cells          # a class with no tests gets no numbers, not "0"
    assert ax.get_title() == "hand case\naccuracy 71.4%, n = 7"
    assert [t.get_text() for t in ax.get_xticklabels()] == list(FAULT_CLASSES)
    plt.close(fig)


def test_calibration_figure_plots_confidence_against_accuracy_per_bin():
    import matplotlib.pyplot as plt

    P = np.zeros((4, 6))
    P[:, 0] = [0.95, 0.95, 0.55, 0.55]      # "none" on top, two confident, two not
    P[:, 1] = 1 - P[:, 0]
    y = ["none", "none", "none", "F1R"]     # the confident pair right, one of the unsure pair
    fig = calibration_figure(y, P, n_bins=10)
    ax, axh = fig.axes
    x, acc = ax.lines[1].get_data()          # line 0 is the diagonal
    assert np.allclose(x, [0.55, 0.95]) and np.allclose(acc, [0.5, 1.0])
    assert "ECE 0.050, n = 4" in ax.get_title()        # (2 |0.5 - 0.55| + 2 |1 - 0.95|) / 4
    assert sum(p.get_height() for p in axh.patches) == 4
    plt.close(fig)


def test_accuracy_by_bins_on_a_hand_case():
    y = ["F1R", "F1R", "F2L", "F2L", "all", "none"]
    pred = ["none", "F1R", "F2L", "F2L", "all", "none"]
    size = [0.08, 0.09, 0.15, 0.20, 0.30, np.nan]
    rows = accuracy_by_bins(y, pred, size, [0.08, 0.10, 0.20, 0.30])
    assert [(r["lo"], r["hi"], r["n"]) for r in rows] == [(0.08, 0.10, 2), (0.10, 0.20, 1), (0.20, 0.30, 2)]
    assert [r["accuracy"] for r in rows] == [0.5, 1.0, 1.0]      # 0.20 opens the last bin, 0.30 closes it
    assert accuracy_by_bins(y, pred, size, [0.5, 1.0]) == [{"lo": 0.5, "hi": 1.0, "n": 0, "accuracy": None}]
    with pytest.raises(ValueError, match="increasing"):
        accuracy_by_bins(y, pred, size, [0.2, 0.1])
    with pytest.raises(ValueError, match="values has 2 rows, y_true 6 and y_pred 6"):
        accuracy_by_bins(y, pred, [0.1, 0.2], [0.0, 1.0])
    with pytest.raises(ValueError, match="values has 6 rows, y_true 6 and y_pred 1"):
        accuracy_by_bins(y, ["none"], size, [0.0, 1.0])            # not broadcast
    # labels are compared as text, as metrics() compares them
    assert accuracy_by_bins([1, 2], ["1", "2"], [0.5, 0.5], [0.0, 1.0])[0]["accuracy"] == 1.0


def _scenarios(n_groups=200, n_right=160, repeats=3):
    """Scenarios whose repeats are all right or all wrong: the worst case for row resampling."""
    truth = np.repeat(np.where(np.arange(n_groups) % 2, "F1R", "none"), repeats)
    right = np.repeat(np.arange(n_groups) < n_right, repeats)
    pred = np.where(right, truth, np.where(truth == "none", "F1R", "none"))
    return truth, pred, np.repeat(np.arange(n_groups), repeats)


def test_grouped_interval_has_the_width_of_its_scenarios_not_its_rows():
    truth, pred, groups = _scenarios()
    iv = grouped_interval(truth, pred, groups, score="accuracy")
    # 160 of 200 independent scenarios right: the binomial interval over scenarios, 0.80 +- 0.055
    half = 1.96 * np.sqrt(0.8 * 0.2 / 200)
    assert iv["estimate"] == pytest.approx(0.8)
    assert iv["low"] == pytest.approx(0.8 - half, abs=0.012) and iv["high"] == pytest.approx(0.8 + half, abs=0.012)
    assert (iv["n_groups"], iv["confidence"]) == (200, 0.95)
    # the same rows taken as 600 independent tests would claim an interval sqrt(3) narrower
    rows = grouped_interval(truth, pred, np.arange(len(truth)), score="accuracy")
    assert (rows["high"] - rows["low"]) * np.sqrt(3) == pytest.approx(iv["high"] - iv["low"], rel=0.2)
    f1 = grouped_interval(truth, pred, groups)
    assert f1["score"] == "macro_f1" and f1["estimate"] == pytest.approx(metrics(truth, pred)["macro_f1"])
    assert f1["low"] < f1["estimate"] < f1["high"]
    assert grouped_interval(truth, pred, groups, seed=3) == grouped_interval(truth, pred, groups, seed=3)


def test_grouped_interval_of_a_perfect_locator_is_a_point_and_bad_input_is_refused():
    truth, _, groups = _scenarios(n_groups=10)
    iv = grouped_interval(truth, truth, groups, n_resamples=200)
    assert (iv["estimate"], iv["low"], iv["high"]) == (1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="30, 29 and 30 rows"):
        grouped_interval(truth, truth[:-1], groups)
    with pytest.raises(ValueError, match="at least two groups, got 1"):
        grouped_interval(truth, truth, np.zeros(len(truth)))
    with pytest.raises(ValueError, match="'macro_f1' or 'accuracy', got 'recall'"):
        grouped_interval(truth, truth, groups, score="recall")


def test_flat_metrics_names_each_bin_by_its_edges():
    y = ["F1R", "F1R", "F2L", "none"]
    pred = ["none", "F1R", "F2L", "none"]
    bins = accuracy_by_bins(y, pred, [0.08, 0.09, 0.25, np.nan], [0.08, 0.10, 0.20, 0.30])
    flat = flat_metrics({"accuracy": 0.75, "by_fault_size": bins}, prefix="cv_")
    # the empty 10-20 % bin has no accuracy to log
    assert flat == {"cv_accuracy": 0.75, "cv_by_fault_size.0.08-0.1": 0.5, "cv_by_fault_size.0.2-0.3": 1.0}
    assert flat_metrics({"mass_change": [{"lo": 0.15, "hi": 0.2, "n": 3, "accuracy": 2 / 3}]}, "holdout_by_") == {
        "holdout_by_mass_change.0.15-0.2": pytest.approx(2 / 3)}
    assert flat_metrics({"notes": [1, 2]}) == {}                  # other lists are not metrics


def test_plots_are_written(tmp_path):
    y, pred, P = _fake(300)
    cm = plot_confusion_matrix(y, pred, tmp_path / "cm.png", title="toy hold-out")
    cal = plot_calibration(y, P, tmp_path / "cal.png")
    for p in (cm, cal):
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 5000


def test_score_table_on_holdout(toy, features):
    from pipeline.learn.evaluate import score_table
    from pipeline.learn.svm import make_svm

    model = make_svm(k_features=None).fit(toy[features], toy["fault_corner"])
    table = toy.copy()
    table.loc[table.index[:3], "fault_corner"] = None  # an unlabelled test
    m, pred = score_table(model, table)
    assert m["n"] == len(table) - 3 and m["accuracy"] > 0.9
    assert {"fault_corner", "true_fault_corner", "rank_true", "p_F2R"} <= set(pred.columns)
    assert pred["rank_true"].isna().sum() == 3


def test_holdout_breakdown_sizes_faulty_tests_only():
    import pandas as pd

    from pipeline.stages.evaluate import holdout_breakdown

    t = pd.DataFrame({"fault_corner": ["none", "F1R", "all", "F2L"],
                      "dk": [0.0, -0.09, 0.25, 0.12],           # the signed largest change (features stage)
                      "mass_change": [0.16, 0.17, 0.22, 0.24]})
    pred = ["none", "none", "all", "F2L"]
    out = holdout_breakdown(t, pred, {"fault_size": [0.0, 0.10, 0.30], "mass_change": [0.15, 0.20, 0.25]})
    # the healthy test has no size (counted at 0 it would make the first bin 1 of 2); the 9 % softening was missed
    assert [(b["n"], b["accuracy"]) for b in out["fault_size"]] == [(1, 0.0), (2, 1.0)]
    assert [(b["n"], b["accuracy"]) for b in out["mass_change"]] == [(2, 0.5), (2, 1.0)]
    with pytest.raises(KeyError, match="evaluate.breakdown.speed: no such column"):
        holdout_breakdown(t, pred, {"speed": [0.9, 1.1]})


def test_only_a_tests_own_features_decide_whether_it_is_scorable():
    """A reference model's ref.<feature> columns are its record's: they count neither way, as in scoring."""
    import pandas as pd

    from pipeline.stages.evaluate import unscorable

    feats = ["s.a", "s.b", "input.iso_temp_c", "ref.s.a", "ref.s.b", "ref.input.iso_temp_c"]
    t = pd.DataFrame({"s.a": [1.0, np.nan], "s.b": [np.nan, np.nan], "input.iso_temp_c": [20.0, 20.0],
                      "ref.s.a": [np.nan, 1.0], "ref.s.b": [np.nan, 1.0], "ref.input.iso_temp_c": [np.nan, 1.0]})
    # row 0: half its own features there (not above 0.5) although its record is all NaN; row 1: none of its own
    assert unscorable(t, feats, 0.5).tolist() == [False, True]


def test_a_trained_bundle_loads_with_its_meta_and_bad_meta_is_named(tmp_path):
    """evaluate and the model studies read models/<name>/ as the train stage writes it; a missing,
    broken or featureless meta.json is refused naming the file, not as a KeyError later."""
    from sklearn.dummy import DummyClassifier

    from pipeline.learn.persist import save_estimator
    from pipeline.stages.evaluate import load_trained

    X, y = np.arange(12.0).reshape(6, 2), np.array(["none", "F1R"] * 3)
    est = DummyClassifier(strategy="prior").fit(X, y)
    folder = tmp_path / "hgb"
    save_estimator(est, folder / "model.joblib")
    with pytest.raises(FileNotFoundError, match=r"hgb: model.joblib has no meta.json beside it"):
        load_trained(tmp_path, "hgb")
    (folder / "meta.json").write_text("{not json")
    with pytest.raises(ValueError, match=r"meta.json: not readable JSON"):
        load_trained(tmp_path, "hgb")
    (folder / "meta.json").write_text(json.dumps({"name": "hgb", "features": []}))
    with pytest.raises(ValueError, match=r"meta.json: lists no 'features'"):
        load_trained(tmp_path, "hgb")
    (folder / "meta.json").write_text(json.dumps({"name": "hgb", "features": ["s.a", "s.b"]}))
    again, meta = load_trained(tmp_path, "hgb")
    assert meta["features"] == ["s.a", "s.b"]
    np.testing.assert_array_equal(again.predict_proba(X), [[0.5, 0.5]] * 6)
    with pytest.raises(FileNotFoundError, match=r"no saved model at .*svm.model.joblib"):
        load_trained(tmp_path, "svm")
