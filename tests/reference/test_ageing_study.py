"""The reference-ageing study's own arithmetic: drifted records and the paired gain."""

import numpy as np
import pytest

from pipeline.bench.reference_ageing import aged, gain_interval, gain_reading
from pipeline.scenarios.spec import RunSpec


def test_a_drift_adds_sigma_times_z_to_each_records_scatter_and_nothing_else():
    specs = [RunSpec(run_id=f"r{i}", dataset="holdout", group=i, repeat=0, seed=i, preset="resatec",
                     scatter=(0.01, -0.02, 0.0, 0.03)) for i in range(2)]
    z = np.array([[1.0, -1.0, 2.0, 0.0], [0.5, 0.5, -0.5, -0.5]])
    assert aged(specs, 0.0, z) == specs
    out = aged(specs, 0.02, z)
    assert out[0].scatter == pytest.approx((0.03, -0.04, 0.04, 0.03))
    assert out[1].scatter == pytest.approx((0.02, -0.01, -0.01, 0.02))
    assert [o.run_id for o in out] == ["r0", "r1"] and out[0].seed == 0


def test_the_gain_is_the_macro_f1_difference_on_the_same_tests():
    truth = ["a", "a", "b", "b"] * 10
    worse = ["a", "b", "b", "b"] * 10
    groups = np.repeat(np.arange(20), 2)
    g = gain_interval(truth, truth, worse, groups, n_resamples=300)
    # the worse one: F1(a) = 2/3 (precision 1, recall 1/2), F1(b) = 0.8 (precision 2/3, recall 1)
    assert g["estimate"] == pytest.approx(1.0 - (2 / 3 + 0.8) / 2)
    assert g["low"] > 0 and gain_reading(g["low"], g["high"]) == "holds" and g["n_groups"] == 20
    same = gain_interval(truth, worse, worse, groups, n_resamples=300)
    assert same["estimate"] == same["low"] == same["high"] == 0.0
    back = gain_interval(truth, worse, truth, groups, n_resamples=300)
    assert gain_reading(back["low"], back["high"]) == "lost"
    assert gain_reading(-0.01, 0.02) == "undecided"
