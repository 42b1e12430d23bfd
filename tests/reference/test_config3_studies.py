"""The config-3 studies' own arithmetic: the change-only design, per-corner temperature factors, the rig's heat coefficient, the linear rig."""

import numpy as np
import pytest
from sklearn.metrics import accuracy_score

from pipeline.bench.change_only import ChangeOnlyLocator
from pipeline.bench.config3_model import corner_scatter

from tests.reference.test_locator import NAMES, MassRecorder, hgb, screens


@pytest.fixture(scope="module")
def toy():
    t = screens()
    rng = np.random.default_rng(1)
    t["input.iso_temp_c"] = rng.uniform(10.0, 40.0, len(t))
    t["ref.input.iso_temp_c"] = rng.uniform(10.0, 25.0, len(t))
    cols = [c for c in t.columns if "." in c]
    return t[t["group"] < 100], t[t["group"] >= 100], cols


def test_change_only_reads_the_change_and_never_the_level(toy):
    fit, test, cols = toy
    loc = ChangeOnlyLocator(front=MassRecorder(), classifier=hgb()).fit(fit[cols], fit["fault_corner"])
    assert loc.inputs_ == ["input.iso_temp_c"]
    # the input as it is and as test minus record, then the front's 9 differences (the identity front passes the
    # input through too); no test block
    assert loc._design(test[cols]).shape == (len(test), 2 + len(NAMES) + 1)
    assert accuracy_score(test["fault_corner"], loc.predict(test[cols])) >= 0.95
    shifted = test[cols].copy()
    offset = np.linspace(-30.0, 30.0, len(NAMES))
    shifted[NAMES] += offset
    shifted[["ref." + n for n in NAMES]] += offset
    np.testing.assert_array_equal(loc.predict_proba(shifted), loc.predict_proba(test[cols]))


def test_corner_factors_put_each_corner_at_its_own_temperature():
    # mean 16 degC: the model softens all four to 1 - 0.005 * 4 = 0.98; the warm pair is at 0.96, the cool pair at 1.0
    got = corner_scatter([20.0, 20.0, 12.0, 12.0], alpha=0.005, alpha_model=0.005, reference_c=12.0)
    np.testing.assert_allclose(got, [0.96 / 0.98 - 1, 0.96 / 0.98 - 1, 1 / 0.98 - 1, 1 / 0.98 - 1], rtol=1e-12)
    # a steeper true coefficient at one temperature everywhere: a uniform extra softening, 1 - 0.006 * 10 over 1 - 0.0037 * 10
    np.testing.assert_allclose(corner_scatter([22.0] * 4, 0.006, 0.0037, 12.0), [0.94 / 0.963 - 1] * 4, rtol=1e-12)
    assert corner_scatter([15.0] * 4, 0.0037, 0.0037, 12.0) == (0.0, 0.0, 0.0, 0.0)


def test_the_rigs_heat_coefficient_is_read_off_its_cold_and_hot_fits():
    from pipeline.bench.resatec_heat import rig_coefficient

    def fit(kz):
        return {"corners": {k: {"kz": v} for k, v in zip(("F1R", "F1L", "F2R", "F2L"), kz)}}

    def card(t):
        return {"temperatures": dict(zip(("F1R", "F1L", "F2R", "F2L"), t))}

    twin = {"configs": {2: {"cold": fit([100.0] * 4), "hot": fit([90.0, 90.0, 80.0, 80.0])}}}
    camp = {"configs": {2: {"cold": card([10.0] * 4), "hot": card([30.0, 30.0, 30.0, 50.0])}}}
    # per corner 0.1/20, 0.1/20, 0.2/20, 0.2/40
    assert rig_coefficient(twin, camp) == pytest.approx((0.005 + 0.005 + 0.01 + 0.005) / 4, rel=1e-12)


def test_the_shipped_rig_and_training_model_disagree_on_the_resatec_and_agree_on_the_rubber():
    import yaml

    from pipeline.bench.resatec_heat import rig_coefficient
    from pipeline.config import compose, to_dict
    from pipeline.paths import repo_root

    c = to_dict(compose([]))
    twin = yaml.safe_load((repo_root() / c["campaign"]["twin_table"]).read_text())
    alpha = c["scenarios"]["temperature"]["alpha_per_c"]
    assert rig_coefficient(twin, c["campaign"], 2) == pytest.approx(0.0058, abs=5e-5)
    assert alpha["resatec"] == 0.0037
    assert rig_coefficient(twin, c["campaign"], 9) == pytest.approx(alpha["rubber"], abs=5e-5)


def test_corner_factors_reach_the_simulated_mounts_through_realise():
    """What the study hands the simulator comes out as each corner's stiffness at its own temperature."""
    import dataclasses

    from pipeline.bench.config3_model import PRESET
    from pipeline.config import compose, to_dict
    from pipeline.presets import load_presets
    from pipeline.scenarios import sample_runs
    from pipeline.scenarios.realise import SimContext, realise

    c = to_dict(compose([]))
    sc = c["scenarios"]
    ctx = SimContext(base={k: c[k] for k in ("screen", "exciter", "envelope", "sim")}, presets=load_presets([PRESET]),
                     scenarios=sc)
    ref_c = float(sc["temperature"]["reference_c"])
    alpha_model = float(sc["temperature"]["alpha_per_c"]["resatec"])
    base = dataclasses.replace(sample_runs(dict(sc, n_runs=1), "holdout")[0], preset=PRESET, dk=(0.0,) * 4,
                               dkx=(0.0,) * 4, scatter=(0.0,) * 4, mass_change=0.0, cg_shift_x=0.0, cg_shift_z=0.0,
                               iso_temp_c=ref_c)
    k0 = realise(base, ctx)[0].isolators.kz
    mounts, card = [11.3, 11.1, 10.5, 10.6], [17.8, 17.6, 11.4, 18.7]      # config 2's cold mounts, config 3's card
    spec = dataclasses.replace(base, iso_temp_c=float(np.mean(card)),
                               scatter=corner_scatter(mounts, 0.0058, alpha_model, ref_c, told=card))
    k = realise(spec, ctx)[0].isolators.kz
    np.testing.assert_allclose(k / k0, 1.0 - 0.0058 * (np.asarray(mounts) - ref_c), rtol=1e-12)


def test_the_linear_rig_keeps_each_resatec_tangent_at_its_operating_point():
    """linear-rig's override swaps the Resatec's softplus for F = kz d with the same tangent where the
    shipped law sits at its static load (the twin table's cold fit of config 3: new mounts, old at F2R)."""
    import yaml

    from pipeline.bench.linear_rig import VARIANTS
    from pipeline.config import compose, to_dict
    from pipeline.dynamics.config import screen_from_cfg
    from pipeline.names import CORNERS
    from pipeline.paths import repo_root
    from pipeline.rig.campaign import Campaign
    from pipeline.rig.isolators import static_compression, vertical_tangent

    class NoScatter:
        def standard_normal(self):
            return 0.0

    def laws(overrides):
        c = to_dict(compose(overrides))
        camp = Campaign(c["campaign"], screen_from_cfg(c), c["exciter"])
        temps = {k: float(v) for k, v in camp.configs[3]["cold"]["temperatures"].items()}
        return camp.corner_laws(3, temps, NoScatter())

    table = yaml.safe_load((repo_root() / "conf/campaign/calibrated_twin.yaml").read_text())["configs"][3]["cold"]
    shipped, linear = laws(VARIANTS["as configured"]), laws(VARIANTS["linear Resatec"])
    for corner, s, lin in zip(CORNERS, shipped, linear):
        kz, load = table["corners"][corner]["kz"], table["corners"][corner]["load_n"]
        assert (s.law, lin.law) == ("resatec", "linear")
        assert float(vertical_tangent(s, np.array(static_compression(s, load)))) == pytest.approx(kz, rel=1e-6)
        assert lin.kz == pytest.approx(kz, rel=1e-12)


@pytest.mark.parametrize("var, expected", [
    ({"c3": 1, "first": 9, "f1": 0.85}, True),      # config 3 first, more configs first, 0.008 lower: within 0.01
    ({"c3": 1, "first": 8, "f1": 0.86}, True),
    ({"c3": 2, "first": 9, "f1": 0.90}, False),     # config 3 not first
    ({"c3": 1, "first": 7, "f1": 0.90}, False),     # fewer configs first
    ({"c3": 1, "first": 9, "f1": 0.847}, False),    # 0.011 lower
])
def test_a_variant_earns_its_repro_only_by_the_rule(var, expected):
    from pipeline.bench.variant_sets import earns

    def result(c3, first, f1):
        return {"campaign": [{"config": 2, "rank_of_truth": 1}, {"config": 3, "rank_of_truth": c3}],
                "campaign_truth_ranked_first": first, "holdout_macro_f1": f1}

    assert earns(result(3, 8, 0.858), result(**var)) is expected


def test_config3_is_readable_under_the_law_only_if_both_own_world_cards_rank_f2r_first():
    from pipeline.bench.softplus_config3 import OWN_WORLD, readable

    first = {tag: {"rank_of_truth": 1} for tag in OWN_WORLD}
    # the cards with the rig's coefficient, or as the rig builds config 3, do not enter the reading
    assert readable({**first, "cold, alpha 0.0058": {"rank_of_truth": 4}})
    assert not readable({**first, OWN_WORLD[1]: {"rank_of_truth": 2}})
    assert not readable({OWN_WORLD[0]: {"rank_of_truth": 3}, OWN_WORLD[1]: {"rank_of_truth": 1}})


def test_a_rig_effect_moves_the_cold_tests_only_if_the_softplus_model_then_ranks_f2r_first_cold():
    from pipeline.bench.rig_effects import VARIANTS, moves_the_cold_tests

    def reading(cold: int, hot: int) -> dict:
        return {"softplus_trained": {"cold": {3: {"rank_of_truth": cold}}, "hot": {3: {"rank_of_truth": hot}}},
                "shipped": {"cold": {3: {"rank_of_truth": 5}}, "hot": {3: {"rank_of_truth": 1}}}}

    assert moves_the_cold_tests(reading(1, 4))
    assert not moves_the_cold_tests(reading(2, 1))   # the hot tests and the shipped model do not enter it
    # the last variant switches off every effect the others switch off one at a time
    singles = [o for name, v in VARIANTS.items() if name not in ("as configured", "none of the three") for o in v]
    assert VARIANTS["as configured"] == [] and VARIANTS["none of the three"] == singles and len(singles) == 4
