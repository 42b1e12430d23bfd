"""Hydra model nodes -> estimators; fit_model with grouped CV."""

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from pipeline.learn.train import fit_model, from_config, grouped_subsample


def _model_node(name):
    """A model node as ``model=<name>`` composes it: its physics interpolates the scenarios'
    temperature model and its state head comes from ``conf/model/corner_state``."""
    from pipeline.config import compose

    return compose([f"model={name}"]).model


def _raw(name):
    """The model node without the physics step and the mode slots (which need it): the toy
    has no orbits or test card."""
    cfg = OmegaConf.create(OmegaConf.to_container(_model_node(name), resolve=True))
    cfg.estimator.physics = None
    cfg.estimator.modes = None
    cfg.corner_state.physics = None
    return cfg


@pytest.mark.parametrize("name", ["svm", "mlp", "hgb"])
def test_config_nodes_instantiate(name):
    cfg = _model_node(name)
    est, spec = from_config(cfg, ranking=["a.b.c"])
    assert est.named_steps["select"].ranking == ["a.b.c"]
    assert cfg.name == name and "grid" in spec
    assert hasattr(est, "fit") and hasattr(est, "predict_proba")
    # Every locator sits behind the one front end (pipeline.learn.prep), in this order.
    assert [s for s, _ in est.steps][:4] == ["physics", "modes", "contrasts", "select"]
    assert est.named_steps["physics"].alpha_per_c == {"rubber": 0.0069, "resatec": 0.0037, "coil": 0.0}
    if name == "mlp":
        assert est.named_steps["clf"].n_members == 5   # the seed ensemble
    assert cfg.corner_state.physics.alpha_per_c == {"rubber": 0.0069, "resatec": 0.0037, "coil": 0.0}
    assert cfg.corner_state.contrasts is True      # every head reads the corner differences
    assert cfg.corner_state.modes.max_modes == 4   # ... and the mode slots


def test_fit_model_svm_with_search(toy, features):
    cfg = _raw("svm")
    cfg.search.grid = {"C": [1.0, 10.0], "k_features": [8, None]}
    cfg.search.cv = 3
    ranking = pd.DataFrame({"feature": features, "score": np.arange(20.0)[::-1],
                            "rank": np.arange(1, 21)})
    res = fit_model(cfg, toy, ranking=ranking)
    assert res.cv["accuracy"] > 0.85 and res.cv["search"]["n_candidates"] == 4
    assert len(res.oof) == len(toy) == res.n_rows and res.features == features
    assert res.estimator.predict(toy[features]).shape == (len(toy),)
    best = res.cv["search"]["best_params"]
    assert set(res.params) == {"clf__estimator__C", "select__k_features"}
    assert {k: res.params[k] for k in best} == best
    # Fixed hyper-parameters skip the search and refit the same configuration.
    again = fit_model(cfg, toy, ranking=ranking, params=res.params, cv_metrics=False)
    assert "search" not in again.cv and again.params == res.params
    assert all(again.estimator.get_params()[k] == v for k, v in res.params.items())
    np.testing.assert_array_equal(again.estimator.predict(toy[features]), res.estimator.predict(toy[features]))


def test_fit_model_mlp_and_refusals(toy, features):
    cfg = _raw("mlp")
    cfg.estimator.max_epochs = 40
    cfg.estimator.hidden_sizes = [32]
    cfg.search.cv = 3
    res = fit_model(cfg, toy)
    assert res.cv["accuracy"] > 0.85
    with pytest.raises(ValueError, match="no label column"):
        fit_model(cfg, toy.drop(columns="fault_corner"))
    with pytest.raises(ValueError, match="single class"):
        fit_model(cfg, toy.assign(fault_corner="F2R"))


def test_grouped_subsample_keeps_whole_scenarios():
    t = pd.DataFrame({"group": np.repeat(np.arange(10), 3), "x": np.arange(30.0)})
    sub = grouped_subsample(t, 14)
    assert len(sub) == 12                                  # four whole scenarios; a fifth would make 15
    assert set(sub.groupby("group").size()) == {3}
    assert sub["x"].is_monotonic_increasing                # original order ...
    assert (sub.index == sub["x"].astype(int)).all()        # ... and index, so OOF rows map back
    assert grouped_subsample(t, 14).equals(sub)            # seeded
    assert not grouped_subsample(t, 14, random_state=1).equals(sub)
    assert grouped_subsample(t, 30) is t
    with pytest.raises(ValueError, match="max_train_rows must be at least 1"):
        grouped_subsample(t, 0)


def test_max_search_rows_searches_on_fewer_rows_then_refits_the_choice_on_all(toy, monkeypatch):
    import pipeline.learn.train as train_mod

    searches = []

    def recording_search(*args, **kwargs):
        searches.append(real_search(*args, **kwargs))
        return searches[-1]

    real_search = train_mod.search
    monkeypatch.setattr(train_mod, "search", recording_search)
    cfg = _raw("svm")
    cfg.search.cv = 3
    cfg.search.grid = {"C": [0.01, 100.0]}        # neither is the configured C, so the choice must be applied
    cfg.max_train_rows = None
    cfg.max_search_rows = len(toy) // 2
    res = fit_model(cfg, toy)
    # the search's own refit on its half of the rows would be thrown away: it is not run
    assert len(searches) == 1 and not hasattr(searches[0], "best_estimator_")
    assert res.n_rows == len(toy) and 0 < res.n_search_rows <= len(toy) // 2
    assert len(res.oof) == res.n_search_rows                       # the CV metrics ran on the search rows
    truth = toy.loc[res.oof.index, "fault_corner"].astype(str).to_numpy()
    assert (res.oof["y_true"].to_numpy() == truth).all()           # indexed by the caller's rows
    assert res.estimator.named_steps["scale"].n_samples_seen_ == len(toy)   # the final fit saw them all
    C = res.params["clf__estimator__C"]
    assert res.estimator.get_params()["clf__estimator__C"] == C == res.cv["search"]["best_params"]["clf__estimator__C"]
    # without the search cap, the search's own refit is the model, on every row
    cfg.max_search_rows = None
    whole = fit_model(cfg, toy)
    assert whole.estimator is searches[1].best_estimator_
    assert whole.n_rows == whole.n_search_rows == len(whole.oof) == len(toy)
    assert whole.estimator.named_steps["scale"].n_samples_seen_ == len(toy)


def test_max_train_rows_caps_the_fit_and_the_cv(toy):
    cfg = _raw("mlp")
    cfg.estimator.max_epochs = 5
    cfg.estimator.hidden_sizes = [8]
    cfg.search.cv = 3
    cfg.max_train_rows = len(toy) // 2
    res = fit_model(cfg, toy)
    assert 0 < res.n_rows <= len(toy) // 2 and len(res.oof) == res.n_rows
