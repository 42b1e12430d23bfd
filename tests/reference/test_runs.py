"""The simulated commissioning record: one healthy, clean, cool run per scenario, with its mounts."""

import dataclasses

import numpy as np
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


@pytest.mark.parametrize("dataset", ["training", "holdout"])
def test_a_drift_moves_only_the_records_mounts_and_by_its_sigma(sc, dataset):
    exact = reference_specs(sc, dataset, seed=7)
    assert reference_specs(sc, dataset, seed=7, drift=(0.0, 0.0)) == exact
    aged = reference_specs(sc, dataset, seed=7, drift=(0.03, 0.03))
    moved = []
    for e, a in zip(exact, aged, strict=True):
        # every other draw of the record is as it was: the drift has its own stream
        assert dataclasses.replace(a, scatter=e.scatter) == e
        moved += [x - y for x, y in zip(a.scatter, e.scatter)]
    moved = np.asarray(moved)
    assert (moved != 0).all()
    # N(0, 0.03) per corner: the sample sd of 40 or 120 draws lies well within 0.03 x (1 +- 0.35)
    assert 0.0195 < moved.std() < 0.0405 and abs(moved.mean()) < 0.015


# Records as the code before the drift knob (5b39285) drew them for this fixture at seed 7:
# (dataset, index) -> (seed, iso_temp_c, motor_temp_c, speed_factor, scatter).
BEFORE_DRIFT = {
    ("training", 0): (1469265225, 21.6352853536779, 13.378107849858878, 0.9920066513964491,
                      (0.0030523838713130613, 0.017274877826466636, 0.05826198445007942, -0.029576467213288028)),
    ("training", 29): (2086410733, 23.731965956858623, 22.602532257375845, 0.9844962296597032,
                       (0.003644768804060884, -0.017119330011426345, -0.001685626261142342, -0.017730759438818976)),
    ("holdout", 0): (1880887029, 12.836465999456912, 12.399328923385752, 0.9972787528814457,
                     (0.010323896254516, 0.005764600380013333, 0.01803184035676158, -0.0023572747057270887)),
    ("holdout", 9): (167418587, 15.016057044233484, 20.804015233035265, 0.983419966882394,
                     (0.036167276765323136, 0.013122097409824373, -0.01293913358937547, 0.012807392073673981)),
}


@pytest.mark.parametrize("drift", [(0.0, 0.0), (0.01, 0.03)])
def test_the_records_other_draws_are_those_drawn_before_the_drift_knob(sc, drift):
    for (dataset, i), (seed, iso, motor, speed, scatter) in BEFORE_DRIFT.items():
        r = reference_specs(sc, dataset, seed=7, drift=drift)[i]
        assert (r.seed, r.iso_temp_c, r.motor_temp_c, r.speed_factor) == (seed, iso, motor, speed)
        assert (r.scatter == scatter) == (drift == (0.0, 0.0))


def test_each_records_sigma_is_drawn_from_the_range(sc):
    exact = reference_specs(sc, "training", seed=7)
    moved = np.asarray([[x - y for x, y in zip(a.scatter, e.scatter)]
                        for a, e in zip(reference_specs(sc, "training", seed=7, drift=(0.0, 0.03)), exact)])
    # sigma ~ U(0, 0.03): the pooled sd is 0.03 / sqrt(3) = 0.0173, not the 0.03 that sigma = max would give
    assert 0.012 < moved.std() < 0.023
    assert moved.std(axis=1).max() > 3 * moved.std(axis=1).min()


def test_a_bad_drift_range_is_refused_by_name(sc):
    with pytest.raises(ValueError, match=r"reference.drift.holdout: expected 0 <= min <= max, got min 0.04, max 0.01"):
        reference_specs(sc, "holdout", drift=(0.04, 0.01))
    with pytest.raises(ValueError, match=r"reference.drift.training: expected 0 <= min <= max, got min -0.01"):
        reference_specs(sc, "training", drift=(-0.01, 0.02))


def test_the_stage_reads_each_datasets_drift_and_gives_an_absent_one_exact_records():
    from pipeline.stages.simulate_reference import drift_range

    ref = {"drift": {"training": {"min": 0.0, "max": 0.03}}}
    assert drift_range(ref, "training") == (0.0, 0.03) and drift_range(ref, "holdout") == (0.0, 0.0)
    assert drift_range({}, "training") == (0.0, 0.0)
    with pytest.raises(ValueError, match=r"reference.drift.training: expected \{min: <fraction>, max: <fraction>\}"):
        drift_range({"drift": {"training": 0.02}}, "training")
    with pytest.raises(ValueError, match=r"reference.drift: expected a mapping of datasets to \{min, max\}, got 0.02"):
        drift_range({"drift": 0.02}, "training")
    with pytest.raises(ValueError, match=r"reference.drift: unknown dataset 'hold_out'; expected any of \['training', 'holdout'\]"):
        drift_range({"drift": {"hold_out": {"min": 0.0, "max": 0.01}}}, "holdout")
