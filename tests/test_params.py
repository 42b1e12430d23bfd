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
    with pytest.raises(ValueError, match="no config model=nope"):
        load_params(repo_root() / "params.yaml", ["model=nope"])
