"""The reference-holdout study scores the large-holdout study's fresh scenarios, read by its rule."""

from pipeline.bench.large_holdout import fresh_specs
from pipeline.bench.reference_holdout import fresh_scenarios, reading
from pipeline.config import compose, to_dict
from pipeline.scenarios import sample_runs
from pipeline.scenarios.sampler import holdout_config


def test_its_fresh_hold_out_is_the_large_holdout_studys_run_for_run():
    sc = to_dict(compose(["scenarios.holdout.n_runs=30"]))["scenarios"]
    fresh = fresh_scenarios(sc)
    assert sample_runs(holdout_config(fresh), "holdout") == fresh_specs(sc)
    assert sc["holdout"]["n_runs"] == 30        # the configured node is left as it was


def test_the_goal_is_read_from_the_whole_interval():
    assert reading(0.90, 0.93) == "met" and reading(0.85, 0.8999) == "missed"
    assert reading(0.89, 0.91) == "undecided" and reading(0.5, 0.95, goal=0.6) == "undecided"
