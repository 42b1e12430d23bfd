"""The large-holdout study draws a fresh hold-out and pairs its variants run for run."""

import dataclasses

from pipeline.bench.large_holdout import VARIANTS, fresh_specs
from pipeline.config import compose, to_dict
from pipeline.scenarios import sample_runs
from pipeline.scenarios.sampler import holdout_config


def test_fresh_hold_out_has_the_hold_outs_ranges_and_none_of_its_scenarios():
    sc = to_dict(compose([]))["scenarios"]
    fresh = fresh_specs(sc, n_runs=60)
    dvc = sample_runs(holdout_config(sc), "holdout")
    assert len(fresh) == 60 and {s.group for s in fresh} == set(range(20))
    ho = sc["holdout"]["nuisance"]
    assert all(ho["mass"]["change"]["min"] <= s.mass_change <= ho["mass"]["change"]["max"] for s in fresh)
    t = ho["isolator_temperature"]["celsius"]
    assert all(t["min"] <= s.iso_temp_c <= t["max"] for s in fresh)
    assert not {s.seed for s in fresh} & {s.seed for s in dvc}
    assert fresh_specs(sc, n_runs=60) == fresh                       # the draw is the seed's


def test_each_variant_takes_out_its_nuisance_and_keeps_every_other_draw():
    sc = to_dict(compose([]))["scenarios"]
    base = fresh_specs(sc, n_runs=30)
    assert any(s.noise_rms > 0 for s in base) and any(any(s.scatter) for s in base)
    for name, change in VARIANTS.items():
        for a, b in zip(base, (dataclasses.replace(s, **change) for s in base)):
            changed = {f.name for f in dataclasses.fields(a) if getattr(a, f.name) != getattr(b, f.name)}
            assert changed <= set(change), (name, changed)
            assert (a.seed, a.dk, a.mass_change, a.speed_factor) == (b.seed, b.dk, b.mass_change, b.speed_factor)
    off = [dataclasses.replace(s, **VARIANTS["none_of_these"]) for s in base]
    assert all(s.noise_rms == 0 and s.scatter == (0.0,) * 4 and s.cg_shift_x == s.cg_shift_z == 0 for s in off)
