"""params.yaml, the file DVC stages read, stays the composition of conf/."""

import pytest

from pipeline.params import compose_params, load_params
from pipeline.paths import repo_root


def test_params_yaml_is_the_composed_conf():
    # DVC stages read params.yaml; it must not drift from conf/ (python -m pipeline.params rewrites it).
    assert (repo_root() / "params.yaml").read_text() == compose_params()


def test_group_swap_loads_the_named_option():
    cfg = load_params(repo_root() / "params.yaml", ["model=mlp"])
    assert cfg.model.name == "mlp"
    assert cfg.model.estimator._target_ == "pipeline.learn.mlp.make_mlp"


@pytest.mark.parametrize("option", ["mlp", "hgb"])
def test_group_swap_composes_the_option_with_its_defaults(option):
    # train@mlp and train@hgb run on params.yaml composed with model=svm: the swapped model must
    # carry what its own defaults list adds (the shared state head), as `model=<option>` composes it.
    from pipeline.config import compose, to_dict

    cfg = load_params(repo_root() / "params.yaml", [f"model={option}"])
    assert to_dict(cfg)["model"] == to_dict(compose([f"model={option}"]))["model"]
    assert cfg.model.corner_state.modes.max_modes == 4
    assert cfg.model.corner_state.physics.alpha_per_c.rubber == 0.0069


def test_group_swap_errors():
    with pytest.raises(ValueError, match="no config model=nope"):
        load_params(repo_root() / "params.yaml", ["model=nope"])
