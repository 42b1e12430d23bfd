import json

import numpy as np
import pytest

from pipeline.learn.evaluate import (
    align_proba, flat_metrics, metrics, plot_calibration, plot_confusion_matrix,
    rank_of_true_class, write_metrics_json,
)
from pipeline.names import FAULT_CLASSES
from pipeline.stages.evaluate import per_state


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
