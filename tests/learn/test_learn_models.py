"""SVM, MLP and GBDT: learnable toy problem, shuffled labels, save/reload, determinism."""

from pathlib import Path

import joblib
import numpy as np
import pytest

from pipeline.learn.gbt import make_hgb
from pipeline.learn.mlp import TorchMLPClassifier, make_mlp, resolve_device
from pipeline.learn.persist import load_estimator, save_estimator
from pipeline.learn.svm import expand_grid, make_svm, search

from learn_toy import split

MLP_FAST = dict(hidden_sizes=(32,), max_epochs=60, patience=10, lr=3e-3, batch_size=32)


def _models():
    return {
        "svm": lambda: make_svm(k_features=None),
        "mlp": lambda: make_mlp(**MLP_FAST),
        # The toy has no orbits or test card, so the trees train on the raw features.
        "hgb": lambda: make_hgb(physics=None, max_iter=100),
    }


@pytest.mark.parametrize("name", ["svm", "mlp", "hgb"])
def test_learnable_toy_reaches_high_accuracy(toy, features, name):
    train, test = split(toy)
    model = _models()[name]().fit(train[features], train["fault_corner"])
    acc = np.mean(model.predict(test[features]) == test["fault_corner"].to_numpy())
    assert acc >= 0.9, f"{name} accuracy {acc:.2f}"
    proba = model.predict_proba(test[features])
    assert proba.shape == (len(test), 6)
    np.testing.assert_allclose(proba.sum(axis=1), 1.0, atol=1e-6)
    assert set(model.classes_) == set(toy["fault_corner"])


@pytest.mark.parametrize("name", ["svm", "mlp", "hgb"])
def test_shuffled_labels_stay_near_chance(toy_shuffled, features, name):
    train, test = split(toy_shuffled)
    model = _models()[name]().fit(train[features], train["fault_corner"])
    acc = np.mean(model.predict(test[features]) == test["fault_corner"].to_numpy())
    assert acc < 0.35, f"{name} accuracy {acc:.2f} on shuffled labels (chance 1/6)"


@pytest.mark.parametrize("name", ["svm", "mlp", "hgb"])
def test_save_and_reload_predicts_the_same(toy, features, name, tmp_path):
    model = _models()[name]().fit(toy[features], toy["fault_corner"])
    path = save_estimator(model, tmp_path / "models" / f"{name}.joblib")
    again = load_estimator(path)
    np.testing.assert_array_equal(again.predict_proba(toy[features]), model.predict_proba(toy[features]))
    np.testing.assert_array_equal(again.predict(toy[features]), model.predict(toy[features]))
    assert not list(path.parent.glob("*.tmp"))


def test_mlp_is_deterministic_and_stops_early(toy, features):
    X, y = toy[features], toy["fault_corner"]
    a = TorchMLPClassifier(**MLP_FAST, random_state=7, device="cpu").fit(X, y)
    b = TorchMLPClassifier(**MLP_FAST, random_state=7, device="cpu").fit(X, y)
    np.testing.assert_array_equal(a.predict_proba(X), b.predict_proba(X))
    c = TorchMLPClassifier(**MLP_FAST, random_state=8, device="cpu").fit(X, y)
    assert not np.array_equal(a.predict_proba(X), c.predict_proba(X))
    long = TorchMLPClassifier(hidden_sizes=(32,), max_epochs=500, patience=5, lr=1e-2).fit(X, y)
    assert long.n_epochs_ < 500 and long.best_epoch_ <= long.n_epochs_
    assert a.classes_.dtype == object and a.predict(X)[:3].tolist()[0] in set(y)


def test_mlp_ensemble_averages_its_seeded_members(toy, features):
    X, y = toy[features], toy["fault_corner"]
    one = TorchMLPClassifier(**MLP_FAST, random_state=3, device="cpu").fit(X, y)
    ens = TorchMLPClassifier(**MLP_FAST, random_state=3, device="cpu", n_members=3).fit(X, y)
    assert len(ens.members_) == 3 and len(one.members_) == 1
    # member 0 is the single network of the same seed, member i the one seeded 3 + i
    np.testing.assert_array_equal(ens.members_[0]["state_dict"]["0.weight"], one.members_[0]["state_dict"]["0.weight"])
    third = TorchMLPClassifier(**MLP_FAST, random_state=5, device="cpu").fit(X, y)
    members = [one.predict_proba(X), TorchMLPClassifier(**MLP_FAST, random_state=4, device="cpu").fit(X, y)
               .predict_proba(X), third.predict_proba(X)]
    np.testing.assert_allclose(ens.predict_proba(X), np.mean(members, axis=0), rtol=0, atol=1e-12)
    assert not np.allclose(members[0], members[2])          # the seeds do differ
    assert (ens.n_epochs_, ens.best_epoch_) == (one.n_epochs_, one.best_epoch_)
    with pytest.raises(ValueError, match="n_members must be >= 1, got 0"):
        TorchMLPClassifier(n_members=0).fit(X, y)


def test_mlp_pickled_before_the_ensemble_still_predicts():
    # Written by pipeline.learn.mlp at f449409, when the class held one network as
    # median_/mean_/scale_/state_dict_: older MLflow registry versions are such pickles.
    old = joblib.load(Path(__file__).parent / "data" / "mlp_before_ensemble.joblib")
    clf = old["model"]
    assert clf.n_members == 1 and len(clf.members_) == 1
    assert not hasattr(clf, "state_dict_")
    np.testing.assert_allclose(clf.predict_proba(old["X"]), old["proba"], rtol=0, atol=1e-12)
    assert clf.get_params()["n_members"] == 1


def test_mlp_refuses_single_class_and_bad_params(toy, features):
    with pytest.raises(ValueError, match="only one class 'none'"):
        TorchMLPClassifier().fit(toy[features], ["none"] * len(toy))
    with pytest.raises(ValueError, match="val_fraction"):
        TorchMLPClassifier(val_fraction=1.5).fit(toy[features], toy["fault_corner"])


def test_resolve_device(monkeypatch):
    import torch

    assert resolve_device("cpu").type == "cpu"
    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)       # what a GPU host reports
    assert resolve_device("auto") == torch.device("cuda") and resolve_device(None).type == "cuda"
    assert resolve_device("cpu").type == "cpu"                          # an explicit choice wins
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    assert resolve_device("auto") == torch.device("cpu")


def test_grouped_search_svm(toy, features):
    pipe = make_svm()
    grid = expand_grid(pipe, {"C": [1.0, 10.0], "k_features": [5, None]})
    assert set(grid) == {"clf__estimator__C", "select__k_features"}
    gs = search(pipe, toy[features], toy["fault_corner"], toy["group"],
                {"C": [1.0, 10.0], "k_features": [5, None]}, cv=3)
    assert gs.best_score_ > 0.8 and gs.n_splits_ == 3
    with pytest.raises(ValueError, match="matches no parameter"):
        expand_grid(pipe, {"nonsense": [1]})
