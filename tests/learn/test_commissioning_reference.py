"""The commissioning-reference study's reference runs: the scenario's own mounts, new and clean."""

import numpy as np

from pipeline.bench.commissioning_reference import COMMISSIONING_C, _delta_columns, reference_specs
from pipeline.config import compose, to_dict
from pipeline.scenarios import sample_runs


def test_each_scenario_gets_one_healthy_clean_cool_reference_with_its_own_scatter():
    sc = to_dict(compose(["scenarios.n_runs=90"]))["scenarios"]
    refs = reference_specs(sc)
    first = {}
    for s in sample_runs(sc, "training"):
        first.setdefault(s.group, s)
    assert [r.group for r in refs] == sorted(first) and len(refs) == 30
    for r in refs:
        s = first[r.group]
        assert (r.preset, r.scatter, r.weight_setting, r.sensor_family) == (s.preset, s.scatter, s.weight_setting, s.sensor_family)
        assert r.fault_corner == "none" and r.dk == r.dkx == (0.0,) * 4
        assert r.mass_change == r.cg_shift_x == r.cg_shift_z == 0.0
        assert COMMISSIONING_C[0] <= r.iso_temp_c <= COMMISSIONING_C[1] and r.seed != s.seed
    assert any(any(r.scatter) for r in refs) and reference_specs(sc) == refs


def test_delta_columns_keep_only_differences_with_a_spread():
    d = np.array([[1.0, np.nan, 2.0, 0.5], [3.0, np.nan, 2.0, np.nan]])
    assert _delta_columns(d).tolist() == [True, False, False, False]
