"""Config 3 in the training model: is its fault readable where the simulator's physics holds?

The campaign's config 3 (the old Resatec at F2R) is the one config ``hgb_ref`` misses: read
against config 2's cold record it reads ``all``.  Config 3 differs from config 2 by more than
its F2R mount: Table 6 has its three new mounts 6-7 degC warmer than F2R in the cold tests.
This study puts config 3's test card into the *training* model (the 6-DOF linear screen
``calibrated6/config2_cold``, the scenario temperature model) and scores the shipped
``hgb_ref`` and ``hgb`` on it:

- the record: config 2's cold tests, 5 runs per sensor family at Table 6's corner temperatures;
- config 3: F2R's tangent stiffness +10.0 % (the calibrated twin's, 591 351 against
  537 592 N/m), at Table 6's cold and hot corner temperatures and motor temperatures, weight
  setting 0.9 as the campaign ran, 8 runs per family and condition;
- each corner softened by its own temperature, ``1 - alpha (T_corner - T_ref)``, the test card
  giving the model the mean (``input.iso_temp_c``) as the campaign's does;
- ``alpha``: the training model's Resatec coefficient (``scenarios.temperature``, 0.0037 /degC,
  from Table 8's RBM 1-2 ratios), and the virtual rig's, 0.0058 /degC: the mean over the four
  corners of its 6-DOF hot fit against the cold one (``conf/campaign/calibrated_twin.yaml``,
  config 2; :func:`pipeline.bench.resatec_heat.rig_coefficient`), which the trees are never told.

If the training model's config 3 reads F2R, the campaign's miss lies in what the rig adds (its
Resatec force law, and its steeper temperature response where that is in play), not in the
corner temperatures.  ``python -m pipeline.bench config3-model`` writes
``reports/bench/config3-model.json``; a model study, run by hand; no DVC stage; under a minute.
"""

from __future__ import annotations

import dataclasses

import numpy as np

F2R_CHANGE = 591351.2 / 537592.0 - 1.0
PRESET = "calibrated6/config2_cold"
FAMILIES = ("ICP", "Dysinet")


def corner_scatter(temps, alpha: float, alpha_model: float, reference_c: float) -> tuple[float, ...]:
    """Per-corner stiffness factors, relative to what the model assumes at the mean temperature.

    The run's ``iso_temp_c`` is the mean of ``temps`` (so its test card reads as the campaign's
    does) and the simulator softens every corner by ``1 - alpha_model (T_mean - T_ref)``; the
    returned fractions make corner ``i`` come out at ``1 - alpha (T_i - T_ref)`` instead.
    """
    t = np.asarray(temps, dtype=float)
    return tuple(float(v) for v in (1.0 - alpha * (t - reference_c)) / (1.0 - alpha_model * (t.mean() - reference_c)) - 1.0)


def run() -> dict:
    import pandas as pd
    import yaml

    from pipeline.bench.resatec_heat import rig_coefficient
    from pipeline.config import compose, to_dict
    from pipeline.names import CORNERS
    from pipeline.paths import repo_root, resolve
    from pipeline.reference.pairing import attach, record
    from pipeline.scenarios import sample_runs
    from pipeline.stages.evaluate import load_trained, score_rows
    from pipeline.stages.simulate_reference import simulate_table

    c = to_dict(compose([]))
    sc = c["scenarios"]
    camp = c["campaign"]["configs"]
    temp = sc["temperature"]
    ref_c, alpha_model = float(temp["reference_c"]), float(temp["alpha_per_c"]["resatec"])
    twin_alpha = round(rig_coefficient(yaml.safe_load((repo_root() / c["campaign"]["twin_table"]).read_text()),
                                       c["campaign"]), 4)
    base = sample_runs(dict(sc, n_runs=1), "holdout")[0]
    seeds = np.random.default_rng(20261222)

    def spec(tag: str, i: int, fam: str, cond: dict, dk_f2r: float, alpha: float):
        temps = [float(cond["temperatures"][k]) for k in CORNERS]
        dk = tuple(dk_f2r if k == "F2R" else 0.0 for k in CORNERS)
        return dataclasses.replace(
            base, run_id=f"{tag}/{fam}/{i}", dataset="holdout", group=i, repeat=i, seed=int(seeds.integers(2**31 - 1)),
            preset=PRESET, fault_corner="F2R" if dk_f2r else "none", dk=dk, dkx=dk,
            scatter=corner_scatter(temps, alpha, alpha_model, ref_c), mass_change=0.0, cg_shift_x=0.0, cg_shift_z=0.0,
            iso_temp_c=float(np.mean(temps)), motor_temp_c=float(np.mean(list(cond["motor_temperatures"].values()))),
            weight_setting=0.9, speed_factor=float(seeds.uniform(0.998, 1.002)),
            phase_mismatch_deg=float(seeds.uniform(-3, 3)), speed_mismatch=0.0, sensor_family=fam,
            noise_rms=float(sc["sensor_noise_rms"][fam]))

    variants = {f"{cond}, alpha {a}": (cond, a) for a in (alpha_model, twin_alpha) for cond in ("cold", "hot")}
    specs = [spec("record", i, fam, camp[2]["cold"], 0.0, alpha_model) for fam in FAMILIES for i in range(5)]
    for tag, (cond, a) in variants.items():
        specs += [spec(tag, i, fam, camp[3][cond], F2R_CHANGE, a) for fam in FAMILIES for i in range(8)]
    table = simulate_table(specs, c, desc="config 3 in the training model")
    if (table["error"] != "").any():
        raise RuntimeError(f"runs failed: {table.loc[table['error'] != '', 'error'].head(3).tolist()}")
    table["tag"] = table["run_id"].str.split("/").str[0]
    models = resolve(c["paths"]["models"])
    out: dict = {"f2r_change": F2R_CHANGE, "alpha_model": alpha_model, "alpha_twin": twin_alpha, "variants": {}}
    for name in ("hgb_ref", "hgb"):
        est, meta = load_trained(models, name)
        feats = [f for f in meta["features"] if not f.startswith("ref.")]
        for tag in variants:
            parts = []
            for fam in FAMILIES:
                t = table[(table["tag"] == tag) & (table["sensor_family"] == fam)].reset_index(drop=True)
                if name == "hgb_ref":
                    t = attach(t, record(table[(table["tag"] == "record") & (table["sensor_family"] == fam)], feats), feats)
                parts.append(score_rows(est, t, meta["features"]))
            p = pd.concat(parts)
            mean = p[[k for k in p.columns if k.startswith("p_")]].mean()
            order = list(mean.sort_values(ascending=False).index.str[2:])
            res = {"p": mean.round(4).to_dict(), "predicted": order[0], "rank_of_truth": order.index("F2R") + 1,
                   "test_accuracy": float((p["fault_corner"] == "F2R").mean())}
            out["variants"].setdefault(tag, {})[name] = res
            print(f"{name:7s} {tag}: reads {order[0]} (F2R rank {res['rank_of_truth']}, "
                  f"{res['test_accuracy']:.2f} of tests)", flush=True)
    return out
