"""Corner-state head and the baselines."""

import numpy as np
import pandas as pd
import pytest

from pipeline.learn.baselines import StaticDeflectionRule, has_static_compression, make_majority
from pipeline.learn.corner_state import (
    CornerStateModel, corner_from_dk, evaluate_corner_state, head_from_config, state_from_dk,
)
from pipeline.names import CORNERS, DK_COLUMNS, FAULT_CLASSES

from learn_toy import split

# Corner positions (m): x towards discharge (F2), y to the left (L).
XY = {"F1R": (-1.2, -0.8), "F1L": (-1.2, 0.8), "F2R": (1.2, -0.8), "F2L": (1.2, 0.8)}


def rigid_plate_compressions(k, weight=4e4, xg=0.1, yg=0.0):
    """Static compressions of a rigid body on four springs (statically indeterminate)."""
    x = np.array([XY[c][0] for c in CORNERS])
    y = np.array([XY[c][1] for c in CORNERS])
    k = np.asarray(k, dtype=float)
    B = np.stack([np.ones(4), x, y], axis=1)
    q = np.linalg.solve(B.T @ (k[:, None] * B), weight * np.array([1.0, xg, yg]))
    return B @ q


def _static_table(rng, n_per_class=6):
    rows, labels = [], []
    for label in FAULT_CLASSES:
        for _ in range(n_per_class):
            k = 1e6 * (1 + rng.normal(0, 0.02, 4))
            if label in CORNERS:
                k[CORNERS.index(label)] *= 0.7
            elif label == "all":
                k *= 0.7
            rows.append(rigid_plate_compressions(k))
            labels.append(label)
    df = pd.DataFrame(rows, columns=[f"static_compression_{c}" for c in CORNERS])
    df["fault_corner"] = labels
    return df


def test_static_rule_finds_softened_corner():
    rng = np.random.default_rng(0)
    train, test = _static_table(rng), _static_table(rng)
    rule = StaticDeflectionRule(threshold=0.15).fit(train, train["fault_corner"])
    pred = rule.predict(test)
    np.testing.assert_array_equal(pred, test["fault_corner"].to_numpy())
    proba = rule.predict_proba(test)
    assert proba.shape == (len(test), 6) and set(np.unique(proba)) == {0.0, 1.0} and (proba.sum(axis=1) == 1).all()
    np.testing.assert_array_equal(np.asarray(rule.classes_)[proba.argmax(axis=1)], pred)   # one-hot on the rule's call
    expected = dict(zip(CORNERS, rigid_plate_compressions([1e6] * 4)))
    by_model = StaticDeflectionRule(threshold=0.15, reference="expected", expected=expected).fit(test)
    assert (by_model.predict(test) == test["fault_corner"].to_numpy()).mean() > 0.95


def test_static_rule_needs_compressions():
    t = pd.DataFrame({"static_compression_F1R": [0.01, np.nan]})
    with pytest.raises(ValueError, match="missing"):
        StaticDeflectionRule().fit(t)
    rng = np.random.default_rng(1)
    df = _static_table(rng, 2)
    df.loc[0, "static_compression_F2R"] = np.nan
    assert has_static_compression(df).sum() == len(df) - 1
    rule = StaticDeflectionRule().fit(df, df["fault_corner"])
    with pytest.raises(ValueError, match="unknown static compressions"):
        rule.predict(df)
    assert StaticDeflectionRule(on_missing="none").fit(df).predict(df)[0] == "none"


def test_majority_baseline(toy, features):
    X = toy[features].iloc[:40]
    y = np.array(["F2R"] * 22 + ["none"] * 12 + ["all"] * 6)      # a clear majority, unlike the toy's tie
    m = make_majority().fit(X, y)
    assert (m.predict(toy[features]) == "F2R").all()
    priors = dict(zip(m.classes_, m.predict_proba(X)[0]))
    assert priors == pytest.approx({"F2R": 22 / 40, "all": 6 / 40, "none": 12 / 40})


def test_state_from_dk_and_corner_from_dk():
    assert state_from_dk([-0.2, 0.0, 0.03, 0.2], band=0.05).tolist() == [
        "softer", "healthy", "healthy", "stiffer"]
    dk = pd.DataFrame([[0, 0, 0, 0], [0, 0, -0.2, 0], [-0.2] * 4], columns=list(DK_COLUMNS))
    assert corner_from_dk(dk).tolist() == ["none", "F2R", "all"]


@pytest.mark.filterwarnings("ignore::sklearn.exceptions.ConvergenceWarning")
def test_corner_state_head_learns_dk(toy, features):
    train, test = split(toy)
    head = CornerStateModel(alpha=1.0, band=0.1).fit(train[features], train[list(DK_COLUMNS)])
    dk = head.predict(test[features])
    assert list(dk.columns) == list(DK_COLUMNS)
    m = evaluate_corner_state(test[list(DK_COLUMNS)], dk, band=0.1)
    assert m["dk_mae"] < 0.06 and m["state_accuracy"] > 0.85
    states = head.predict_state(test[features])
    np.testing.assert_array_equal(states.to_numpy(), state_from_dk(dk.to_numpy(), band=0.1))   # the band on its own Δk
    assert (states.to_numpy() != "healthy").any()
    # sklearn's MLP head learns too: clearly better than calling every corner healthy (Δk = 0).
    # (With 16 units on the toy's 168 rows and its early-stopping split of 17, it did not: 0.072 against 0.058.)
    mlp = CornerStateModel(regressor="mlp", hidden_sizes=(64,), k_features=10).fit(
        train[features], train[list(DK_COLUMNS)])
    dk_mlp = mlp.predict(test[features])
    assert dk_mlp.shape == (len(test), 4)
    zero = evaluate_corner_state(test[list(DK_COLUMNS)], 0 * dk_mlp, band=0.1)["dk_mae"]
    assert evaluate_corner_state(test[list(DK_COLUMNS)], dk_mlp, band=0.1)["dk_mae"] < 0.75 * zero


def test_corner_state_head_with_trees(toy, features):
    train, test = split(toy)
    head = CornerStateModel(regressor="hgb", band=0.1).fit(train[features], train[list(DK_COLUMNS)])
    m = evaluate_corner_state(test[list(DK_COLUMNS)], head.predict(test[features]), band=0.1)
    assert m["dk_mae"] < 0.06 and m["state_accuracy"] > 0.85
    assert [s for s, _ in head.pipeline_.steps] == ["select", "reg"]   # NaN go to the trees as they are
    with pytest.raises(ValueError, match="regressor must be 'ridge', 'mlp' or 'hgb', got 'tree'"):
        CornerStateModel(regressor="tree").fit(train[features], train[list(DK_COLUMNS)])
    with pytest.raises(ValueError, match="needs the training runs' mass_change"):
        CornerStateModel(physics=True).fit(train[features].assign(**{
            "input.weight_setting": 0.9, "input.iso_temp_c": 20.0, "input.type_coil": 1.0,
            "input.type_rubber": 0.0, "input.type_resatec": 0.0,
            **{f"steady.{c}.orbit_{q}": 1.0 for c in ("F1R", "F1L", "F2R", "F2L") for q in ("length", "width", "angle")}}),
            train[list(DK_COLUMNS)])


@pytest.mark.parametrize("model", ["svm", "mlp", "hgb"])
def test_head_is_built_from_the_models_composed_node(model):
    from pipeline.config import compose, to_dict

    node = to_dict(compose([f"model={model}"]))["model"]["corner_state"]
    head = head_from_config(node, ranking=["a", "b"], random_state=3)
    got = head.get_params()
    assert {k: got[k] for k in node} == node          # every configured value reaches the head
    assert got["ranking"] == ["a", "b"] and got["random_state"] == 3
    assert (got["regressor"], got["band"], got["contrasts"]) == ("hgb", 0.05, True)


def test_head_config_missing_or_misspelt_is_an_error_naming_it():
    with pytest.raises(ValueError, match=r"model.corner_state of model=svm is missing: .*corner_state: default"):
        head_from_config(None, where="model.corner_state of model=svm")
    with pytest.raises(ValueError, match=r"model.corner_state has unknown key\(s\) \['k_feature'\]"):
        head_from_config({"regressor": "hgb", "k_feature": 10})
