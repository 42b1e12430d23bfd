"""Hydra model nodes -> estimators; fit_model with grouped CV."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from pipeline.learn.train import fit_model, from_config

CONF = Path(__file__).resolve().parents[2] / "conf" / "model"


def _model_node(name):
    """A model node as composed: its physics interpolates the scenarios' temperature model."""
    scenarios = OmegaConf.load(CONF.parent / "scenarios" / "default.yaml")
    return OmegaConf.merge({"scenarios": scenarios, "seed": 0}, {"model": OmegaConf.load(CONF / f"{name}.yaml")}).model


def _raw(name):
    """The model node without the physics step: the toy has no orbits or test card."""
    cfg = OmegaConf.load(CONF / f"{name}.yaml")
    cfg.estimator.physics = None
    cfg.corner_state.physics = None
    return cfg


@pytest.mark.parametrize("name", ["svm", "mlp", "hgb"])
def test_config_nodes_instantiate(name):
    cfg = _model_node(name)
    est, spec = from_config(cfg, ranking=["a.b.c"])
    assert est.named_steps["select"].ranking == ["a.b.c"]
    assert cfg.name == name and "grid" in spec
    assert hasattr(est, "fit") and hasattr(est, "predict_proba")
    # The trees sit behind the physics normaliser; the SVM and MLP see the raw features.
    assert ("physics" in est.named_steps) == (name == "hgb")
    assert ("contrasts" in est.named_steps) == (name == "hgb")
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
    assert len(res.oof) == len(toy) and res.features == features
    assert res.estimator.predict(toy[features]).shape == (len(toy),)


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
