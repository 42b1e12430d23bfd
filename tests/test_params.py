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


def test_option_overrides_reach_the_swapped_option_only(tmp_path):
    # What conf/experiment/smoke.yaml does for train@hgb: params.yaml's own model is svm.
    path = tmp_path / "params.yaml"
    path.write_text(compose_params(["+experiment=smoke"]))
    hgb = load_params(path, ["model=hgb"]).model
    assert (hgb.estimator.max_iter, hgb.estimator.learning_rate) == (150, 0.1)
    assert hgb.estimator.max_leaf_nodes == 15                        # the rest is conf/model/hgb.yaml's
    assert hgb.estimator.physics.alpha_per_c.rubber == 0.0069        # interpolations still resolve
    assert "max_iter" not in load_params(path, ["model=svm"]).model.estimator
    assert load_params(path, ["model=mlp"]).model.estimator.max_epochs == load_params(
        repo_root() / "params.yaml", ["model=mlp"]).model.estimator.max_epochs


def test_option_overrides_that_name_nothing_are_errors():
    from pipeline.config import apply_option_overrides, compose

    cfg = compose(["model=hgb", "+option_overrides.model.hgb.estimator.max_iters=300"])
    with pytest.raises(ValueError, match=r"option_overrides.model.hgb: model=hgb has no key 'estimator.max_iters'"):
        apply_option_overrides(cfg)
    cfg = compose(["+option_overrides.scenarios.default.n_runs=10"])
    with pytest.raises(ValueError, match=r"option_overrides.scenarios: only model can be overridden per option"):
        apply_option_overrides(cfg)
    cfg = compose(["+option_overrides.model.hgb.estimator.max_iters=300"])   # svm chosen: nothing to apply
    assert apply_option_overrides(cfg).model.name == "svm"


def test_cli_applies_option_overrides_and_names_a_misspelt_key():
    # `screenwatch <verb> key=value` (Hydra's own composition) goes through the same merge as the swap.
    import subprocess
    import sys

    res = subprocess.run([sys.executable, "-m", "pipeline.cli", "modal", "+option_overrides.model.svm.estimator.Cx=5"],
                         capture_output=True, text=True)
    assert res.returncode == 1
    lines = [line for line in res.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "option_overrides.model.svm: model=svm has no key 'estimator.Cx'" in lines[0]
