"""Scenario grids, samplers, temperature proxies and bad configs."""

import copy

import numpy as np
import pytest

from pipeline.config import compose, to_dict
from pipeline.dynamics import modal_analysis
from pipeline.dynamics.config import screen_from_cfg
from pipeline.names import CORNERS
from pipeline.scenarios import sample_runs, sensitivity_grid, validate_scenarios
from pipeline.scenarios.realise import SimContext, realise
from pipeline.scenarios.sampler import holdout_config
from pipeline.scenarios.temperature import alpha_from_frequency_drop
from pipeline.presets import load_presets


@pytest.fixture(scope="module")
def cfg():
    return to_dict(compose([]))


def test_sensitivity_grid_covers_every_corner(cfg):
    sc = cfg["scenarios"]
    specs = sensitivity_grid(sc)
    sens = sc["sensitivity"]
    assert len(specs) == len(sens["presets"]) * (1 + len(sens["sweeps"]) * len(sens["dk"]))
    for s in specs:
        if s.sweep == "baseline":
            assert s.dk == (0.0,) * 4 and s.fault_corner == "none"
        elif s.sweep == "all":
            assert len(set(s.dk)) == 1 and s.dk[0] != 0
        else:
            changed = [c for c, d in zip(CORNERS, s.dk) if d != 0]
            assert changed == [s.sweep] and s.fault_corner == s.sweep
    f2r = sorted(s.dk[CORNERS.index("F2R")] for s in specs if s.sweep == "F2R" and s.preset == sens["presets"][0])
    assert f2r == pytest.approx([-0.25, -0.2, -0.15, -0.1, -0.05, 0.05, 0.1, 0.15, 0.2, 0.25])


def test_sampler_is_seeded_and_groups_repeats(cfg):
    sc = dict(cfg["scenarios"], n_runs=60)
    a, b = sample_runs(sc), sample_runs(sc)
    assert a == b
    c = sample_runs(dict(sc, seed=sc["seed"] + 1))
    assert a != c
    by_group = {}
    for s in a:
        by_group.setdefault(s.group, []).append(s)
    assert all(len(v) == sc["repeats"] for v in by_group.values())
    for runs in by_group.values():
        assert len({(r.fault_corner, r.dk, r.mass_change, r.iso_temp_c) for r in runs}) == 1
        assert len({r.seed for r in runs}) == len(runs)
    assert {s.fault_corner for s in sample_runs(dict(sc, n_runs=600))} == set(sc["fault"]["classes"])


def test_holdout_ranges_go_beyond_training(cfg):
    sc = cfg["scenarios"]
    tr = sample_runs(dict(sc, n_runs=90))
    ho = sample_runs(dict(holdout_config(sc), n_runs=90), "holdout")
    assert max(s.mass_change for s in tr) <= 0.15 < min(s.mass_change for s in ho)
    assert max(s.iso_temp_c for s in tr) <= 40.0 <= min(s.iso_temp_c for s in ho)


def test_nuisances_switch_off(cfg):
    sc = copy.deepcopy(cfg["scenarios"])
    for node in sc["nuisance"].values():
        node["enabled"] = False
    for s in sample_runs(dict(sc, n_runs=12)):
        assert s.mass_change == 0 and s.speed_factor == 1 and s.noise_rms == 0 and s.scatter == (0.0,) * 4


@pytest.mark.parametrize("mutate, message", [
    (lambda sc: sc["fault"].__setitem__("classes", ["none", "F3X"]), r"scenarios.fault.classes.*F3X"),
    (lambda sc: sc["fault"].__setitem__("size", {"min": 0.3, "max": 0.1}), r"scenarios.fault.size: min 0.3 > max 0.1"),
    (lambda sc: sc["nuisance"]["mass"].__setitem__("change", {"min": -1.5, "max": 0.1}),
     r"scenarios.nuisance.mass.change.min = -1.5"),
    (lambda sc: sc["sensitivity"].__setitem__("sweeps", ["all", "F9"]), r"scenarios.sensitivity.sweeps"),
    (lambda sc: sc.__setitem__("n_runs", 0), r"scenarios.n_runs must be >= 1"),
    (lambda sc: sc.__setitem__("max_failed_fraction", 1.5), r"scenarios.max_failed_fraction must lie in \[0, 1\)"),
    (lambda sc: sc.__setitem__("max_failed_fraction", -0.1), r"scenarios.max_failed_fraction must lie in \[0, 1\)"),
    (lambda sc: sc.__setitem__("dofs", 5), r"scenarios.dofs must be 4 .* or 6"),
    (lambda sc: sc["sensitivity"].__setitem__("dofs", 3), r"scenarios.sensitivity.dofs must be 4"),
    (lambda sc: sc["nuisance"]["motor_desync"].__setitem__("rpm", 0), r"scenarios.nuisance.motor_desync.rpm must be positive"),
    (lambda sc: sc["nuisance"]["motor_desync"].__setitem__("deg", {"min": 90, "max": -90}),
     r"scenarios.nuisance.motor_desync.deg: min 90.0 > max -90.0"),
    (lambda sc: sc.__setitem__("lift_off", ["rubber", "steel"]),
     r"scenarios.lift_off: unknown isolator kind\(s\) \['steel'\]"),
    (lambda sc: sc["sensitivity"].__setitem__("lift_off", ["Coil"]), r"scenarios.sensitivity.lift_off: unknown"),
    (lambda sc: sc.__setitem__("resatec_law", "cubic"), r"scenarios.resatec_law must be 'linear' .* or 'softplus'"),
])
def test_bad_config_fails_naming_the_key(cfg, mutate, message):
    sc = copy.deepcopy(cfg["scenarios"])
    mutate(sc)
    with pytest.raises(ValueError, match=message):
        validate_scenarios(sc)


def test_temperature_coefficient_reproduces_table8(cfg):
    # Table 8, config 9 rubber buffers: RBM 1-3 hot/cold over the Table 6 temperature rise.
    ratios = [4.75 / 5.06, 5.17 / 5.63, 7.82 / 8.34]
    dT = np.mean([31.0 - 11.6, 28.1 - 12.1, 31.7 - 10.4, 33.5 - 12.6]) - 0.0
    alpha = alpha_from_frequency_drop(ratios, 19.2)
    assert alpha == pytest.approx(cfg["scenarios"]["temperature"]["alpha_per_c"]["rubber"], rel=0.02)
    assert 18 < dT < 21
    sc = cfg["scenarios"]
    presets = load_presets(["rubber_new", "coil_d20"])
    ctx = SimContext(base={k: cfg[k] for k in ("screen", "exciter", "envelope", "sim")}, presets=presets, scenarios=sc)
    spec0 = sample_runs(dict(sc, n_runs=1, nuisance={**sc["nuisance"], **{k: {**v, "enabled": False} for k, v in sc["nuisance"].items()}}))[0]
    from dataclasses import replace
    ref = sc["temperature"]["reference_c"]
    for preset, expect in (("rubber_new", np.mean(ratios)), ("coil_d20", 1.0)):
        cold, _ = realise(replace(spec0, preset=preset, iso_temp_c=ref), ctx)
        hot, _ = realise(replace(spec0, preset=preset, iso_temp_c=ref + 19.2), ctx)
        r = [h.freq_hz / c.freq_hz for c, h in zip(modal_analysis(cold), modal_analysis(hot))]
        assert np.mean(r) == pytest.approx(expect, abs=0.003), preset


def test_realised_fault_changes_only_that_corner(cfg):
    sc = cfg["scenarios"]
    ctx = SimContext(base={k: cfg[k] for k in ("screen", "exciter", "envelope", "sim")},
                     presets=load_presets(["coil_d20"]), scenarios=sc)
    grid = [s for s in sensitivity_grid(dict(sc, sensitivity=dict(sc["sensitivity"], presets=["coil_d20"])))
            if s.sweep in ("baseline", "F1L")]
    base, _ = realise(grid[0], ctx)
    soft = next(s for s in grid if s.dk[1] == -0.25)
    p, _ = realise(soft, ctx)
    assert p.isolators.kz / base.isolators.kz == pytest.approx([1, 0.75, 1, 1])
    assert p.isolators.kx / base.isolators.kx == pytest.approx([1, 0.75, 1, 1])
    assert screen_from_cfg(dict(cfg, isolator=ctx.presets["coil_d20"]["isolator"])).isolators.kz == pytest.approx(base.isolators.kz)


def test_calibrated_screen_preset_brings_its_geometry(cfg):
    ctx = SimContext(base={k: cfg[k] for k in ("screen", "exciter", "envelope", "sim")},
                     presets=load_presets(["calibrated/config5_cold"]), scenarios=cfg["scenarios"])
    spec = sensitivity_grid(dict(cfg["scenarios"], sensitivity=dict(cfg["scenarios"]["sensitivity"],
                                                                       presets=["calibrated/config5_cold"])))[0]
    p, _ = realise(spec, ctx)
    assert p.a != cfg["screen"]["a"]                      # the fitted CG position
    f = {m.dof: m.freq_hz for m in modal_analysis(p)}
    assert f["z"] == pytest.approx(2.82, rel=0.01)        # Table 8, config 5 cold, RBM 1


def test_dataset_model_form_comes_from_the_scenarios_and_reaches_the_run(cfg):
    """Training and hold-out runs take ``scenarios.dofs``; the sensitivity grid keeps the
    thesis's 4-DOF model unless ``scenarios.sensitivity.dofs`` says otherwise."""
    sc = dict(cfg["scenarios"], n_runs=3, dofs=6, presets=["calibrated6/config9_cold"],
              sensitivity=dict(cfg["scenarios"]["sensitivity"], presets=["rubber_new"], dofs=4))
    runs = sample_runs(sc) + sample_runs(holdout_config(sc), "holdout")
    assert {s.dofs for s in runs} == {6}
    assert {s.dofs for s in sensitivity_grid(sc)} == {4}
    assert {s.lift_off for s in runs} == {",".join(cfg["scenarios"]["lift_off"])}
    assert {s.lift_off for s in sensitivity_grid(sc)} == {""}          # the thesis's linear isolators
    ctx = SimContext(base={k: cfg[k] for k in ("screen", "exciter", "envelope", "sim")},
                     presets=load_presets(["calibrated6/config9_cold"]), scenarios=sc)
    p, ex = realise(runs[0], ctx)
    assert ex.dofs == 6 and p.Jz is not None and ex.force(np.linspace(0, 1, 5)).shape == (5, 6)
    assert p.isolators.ky.max() < 0.2 * p.isolators.kx.min()     # rubber: soft in lateral shear (Table 8 fit)


def test_six_dof_dataset_refuses_a_screen_without_yaw_inertia(cfg):
    from pipeline.stages.simulate_dataset import check_six_dof_presets

    sc = dict(cfg["scenarios"], dofs=6, presets=["rubber_new"])
    with pytest.raises(ValueError, match=r"scenarios.dofs=6 needs the yaw inertia Jz .*\['rubber_new'\]"):
        check_six_dof_presets(sc, load_presets(["rubber_new"]), cfg["screen"])
    check_six_dof_presets(dict(sc, presets=["calibrated6/config9_cold"]),
                          load_presets(["calibrated6/config9_cold"]), cfg["screen"])


def test_motor_desync_is_drawn_from_the_runs_own_seed(cfg):
    from dataclasses import replace

    from pipeline.scenarios.realise import motor_desync

    sc = cfg["scenarios"]
    specs = sample_runs(dict(sc, n_runs=40))
    draws = [motor_desync(s, sc) for s in specs]
    assert all(rpm == sc["nuisance"]["motor_desync"]["rpm"] for _, rpm in draws)
    offs = np.array([o for o, _ in draws])
    assert np.all(np.abs(offs) <= 90.0) and offs.std() > 20.0
    assert motor_desync(specs[3], sc) == draws[3]                      # reproducible
    assert motor_desync(replace(specs[3], seed=specs[3].seed + 1), sc) != draws[3]
    off = dict(sc, nuisance={**sc["nuisance"], "motor_desync": {**sc["nuisance"]["motor_desync"], "enabled": False}})
    assert motor_desync(specs[3], off) == ((0.0, 0.0), 0.0)
    # the nuisance has its own random stream: the scenario draws do not move when it is switched off
    assert [s.row() for s in sample_runs(dict(off, n_runs=40))] == [s.row() for s in specs]
    ctx = SimContext(base={k: cfg[k] for k in ("screen", "exciter", "envelope", "sim")},
                     presets=load_presets(["calibrated6/config9_cold"]), scenarios=sc)
    _, ex = realise(replace(specs[3], preset="calibrated6/config9_cold"), ctx)
    assert [d.desync_deg for d in ex.drives] == pytest.approx(list(draws[3][0]))


def test_lift_off_runs_record_the_time_each_corner_spent_off_its_mount(cfg):
    """The calibrated rubber screen leaves its mounts in the start and stop (seconds recorded
    per corner); the same run on the linear model records none."""
    from dataclasses import replace

    from pipeline.scenarios.realise import run_chunk

    sc = dict(cfg["scenarios"], n_runs=3, presets=["calibrated6/config9_cold"])
    spec = replace(sample_runs(sc)[0], fault_corner="none", dk=(0.0,) * 4, dkx=(0.0,) * 4)
    assert spec.lift_off == "rubber,coil"
    ctx = SimContext(base={k: cfg[k] for k in ("screen", "exciter", "envelope", "sim")},
                     presets=load_presets(["calibrated6/config9_cold"]), scenarios=sc)
    contact, linear = run_chunk([spec, replace(spec, lift_off="")], ctx)
    assert contact["error"] == linear["error"] == ""
    lifted = [contact[f"lifted_s_{c}"] for c in CORNERS]
    assert min(lifted) > 0.5 and max(lifted) < 0.5 * cfg["envelope"]["duration"]   # 0.85-2.75 s per corner
    assert [linear[f"lifted_s_{c}"] for c in CORNERS] == [0.0] * 4


def test_a_sweep_tolerates_a_few_failed_runs_names_them_and_refuses_more():
    import pandas as pd

    from pipeline.stages.simulate_dataset import check_failures

    t = pd.DataFrame({"dataset": ["training"] * 998 + ["holdout"] * 2,
                      "error": [""] * 997 + ["LinAlgError: Eigenvalues did not converge", "", "RuntimeError: boom"]})
    msg = check_failures(t, 0.002)
    assert msg.startswith("2 of 1000 runs failed (holdout 1, training 1; scenarios.max_failed_fraction=0.002")
    with pytest.raises(RuntimeError, match=r"2 of 1000 runs failed \(holdout 1, training 1"):
        check_failures(t, 0.001)
    with pytest.raises(RuntimeError, match="1 of 1 runs failed"):
        check_failures(t.tail(1), 0.0)                      # the default tolerates none
    assert check_failures(t.assign(error=""), 0.0) == ""


def test_softplus_resatec_runs_use_the_rigs_law_and_record_its_static_compression(cfg):
    """``resatec_law=softplus``: a healthy config-2 run carries each corner at the preset's
    static secant (W / kz_static: 6.8x the linear model's deflection), its mounts soften as
    they unload in the run-down, and the sensitivity grid stays the thesis's linear model."""
    from dataclasses import replace

    from pipeline.scenarios.realise import run_chunk, softplus_kinds

    preset = "calibrated6/config2_cold"
    sc = dict(cfg["scenarios"], n_runs=3, presets=[preset], resatec_law="softplus")
    spec = replace(sample_runs(sc)[0], fault_corner="none", dk=(0.0,) * 4, dkx=(0.0,) * 4)
    base = {k: cfg[k] for k in ("screen", "exciter", "envelope", "sim")}
    presets = load_presets([preset])
    soft_ctx = SimContext(base=base, presets=presets, scenarios=sc, features=cfg["features"])
    lin_ctx = SimContext(base=base, presets=presets, scenarios=dict(sc, resatec_law="linear"), features=cfg["features"])
    assert softplus_kinds(spec, soft_ctx) == ("resatec",) and softplus_kinds(spec, lin_ctx) == ()
    assert softplus_kinds(replace(spec, dataset="sensitivity"), soft_ctx) == ()
    (soft,), (lin,) = run_chunk([spec], soft_ctx), run_chunk([spec], lin_ctx)
    assert soft["error"] == lin["error"] == ""
    ratio = [soft[f"static_compression_{c}"] / lin[f"static_compression_{c}"] for c in CORNERS]
    assert ratio == pytest.approx([6.8182] * 4, rel=1e-4)
    # the arms unload in the run-down's resonance: the mount softens, so its peak comes lower
    assert soft["stop.F1R_z.peak1.freq"] < 0.95 * lin["stop.F1R_z.peak1.freq"]     # 4.7 against 5.4 Hz
    assert soft["lifted_s_F1R"] > 0.1 and lin["lifted_s_F1R"] == 0.0


def test_softplus_needs_the_presets_static_secant_and_leaves_the_linear_datas_hash(cfg):
    from pipeline.stages.simulate_dataset import check_softplus_presets, hashed_scenarios

    sc = dict(cfg["scenarios"], presets=["resatec_new", "calibrated6/config2_cold", "rubber_new"], resatec_law="softplus")
    with pytest.raises(ValueError, match=r"static secant .* Resatec preset\(s\) \['resatec_new'\]"):
        check_softplus_presets(sc, load_presets(sc["presets"]))
    check_softplus_presets(dict(sc, resatec_law="linear"), load_presets(sc["presets"]))
    # the data made before the option existed keeps its name; the softplus data gets its own
    before = {k: v for k, v in cfg["scenarios"].items() if k not in ("resatec_law", "max_failed_fraction")}
    assert hashed_scenarios(dict(cfg["scenarios"], resatec_law="linear")) == before
    assert hashed_scenarios(dict(cfg["scenarios"], resatec_law="softplus")) == dict(before, resatec_law="softplus")
