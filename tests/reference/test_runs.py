"""The simulated commissioning record: one healthy, clean, cool run per scenario, with its mounts."""

import pytest

from pipeline.config import compose, to_dict
from pipeline.reference.runs import reference_specs
from pipeline.scenarios import sample_runs
from pipeline.scenarios.sampler import holdout_config


@pytest.fixture(scope="module")
def sc():
    return to_dict(compose(["scenarios.n_runs=90", "scenarios.holdout.n_runs=30"]))["scenarios"]


@pytest.mark.parametrize("dataset", ["training", "holdout"])
def test_each_scenario_gets_one_healthy_clean_cool_reference_with_its_own_mounts(sc, dataset):
    refs = reference_specs(sc, dataset, seed=7, commissioning_c=(10.0, 25.0))
    first = {}
    for s in sample_runs(sc if dataset == "training" else holdout_config(sc), dataset):
        first.setdefault(s.group, s)
    assert [r.group for r in refs] == sorted(first) and len(refs) == (30 if dataset == "training" else 10)
    for r in refs:
        s = first[r.group]
        assert r.dataset == dataset and r.run_id == f"reference-{dataset}-{r.group:06d}" and r.repeat == 0
        assert (r.preset, r.scatter, r.weight_setting, r.sensor_family) == (s.preset, s.scatter, s.weight_setting, s.sensor_family)
        assert r.fault_corner == "none" and r.dk == r.dkx == (0.0,) * 4
        assert r.mass_change == r.cg_shift_x == r.cg_shift_z == 0.0
        assert 10.0 <= r.iso_temp_c <= 25.0 and 10.0 <= r.motor_temp_c <= 25.0 and r.seed != s.seed
    assert any(any(r.scatter) for r in refs)
    assert reference_specs(sc, dataset, seed=7) == refs != reference_specs(sc, dataset, seed=8)


def test_the_hold_out_references_are_drawn_apart_from_the_trainings(sc):
    tr, ho = reference_specs(sc, "training", seed=7), reference_specs(sc, "holdout", seed=7)
    assert {r.seed for r in tr}.isdisjoint({r.seed for r in ho})


def test_bad_settings_are_refused_by_name(sc):
    with pytest.raises(ValueError, match="reference.datasets: unknown dataset 'sensitivity'"):
        reference_specs(sc, "sensitivity")
    with pytest.raises(ValueError, match="reference.commissioning_c: min 30.0 is above max 20.0"):
        reference_specs(sc, "training", commissioning_c=(30.0, 20.0))
