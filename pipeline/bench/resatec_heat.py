"""The Resatec heat study: the training model with the rig's temperature coefficient for the Resatec.

Two parts of screenwatch read the Resatec's heat response off the thesis's Table 8 and disagree:
the scenarios' temperature model (``scenarios.temperature.alpha_per_c.resatec`` = 0.0037 /degC,
from the RBM 1-2 frequency ratios through ``f ~ sqrt(k)``) and the virtual rig's 6-DOF hot fit
of config 2 (:func:`rig_coefficient`: 0.0058 /degC, the mean over the corners of
``(1 - kz_hot / kz_cold) / (T_hot - T_cold)``).  For the rubber they agree (0.0069 both).  The
config3-model study found that the rig's coefficient turns config 3's hot card from F2R to F1L.

This simulates a 6 000-run training set, its 600-run hold-out and one commissioning run per
scenario with the rig's coefficient for the stiffness (the physics normaliser follows it: its
``alpha_per_c`` is the scenarios'; the damping keeps its own coefficient, since the rig's damping does
not follow temperature at all and the study changes one thing), fits ``hgb_ref`` as configured, and scores it on its own hold-out and on the
campaign.  The control is the same 2 000 scenarios as shipped (the first 6 000 training runs of
the paired table: ``sample_runs`` draws scenario by scenario, so they are the same draws) and
the shipped hold-out, fitted the same way.  The two hold-outs differ in their physics, so their
figures compare only loosely.

The rule, fixed before the first figure: the rig's coefficient earns a full resimulation if the
variant ranks config 3's truth first, ranks at least as many configs' truth first as the control,
and its hold-out macro-F1 is at most 0.01 below the control's.  The coefficient is the rig's
calibration to Table 8, set before any campaign score was seen; no campaign figure chooses it.

``python -m pipeline.bench resatec-heat`` writes ``reports/bench/resatec-heat.json``.
A model study, run by hand; no DVC stage.  About 25 minutes on 2 cores (8 800 runs, two fits).
"""

from __future__ import annotations

import time

import numpy as np

N_RUNS = 6000
N_HOLDOUT = 600
MAX_DROP = 0.01


def rig_coefficient(twin: dict, campaign: dict, config: int = 2) -> float:
    """The rig's Resatec stiffness coefficient, 1/degC, from the calibrated twin's cold and hot fits of ``config``.

    ``twin``: ``conf/campaign/calibrated_twin.yaml`` (``configs.<n>.<cond>.corners.<corner>.kz``);
    ``campaign``: the ``campaign`` node (Table 6's corner temperatures).
    """
    from pipeline.names import CORNERS

    fits, temps = twin["configs"][config], campaign["configs"][config]
    vals = [(1.0 - float(fits["hot"]["corners"][k]["kz"]) / float(fits["cold"]["corners"][k]["kz"]))
            / (float(temps["hot"]["temperatures"][k]) - float(temps["cold"]["temperatures"][k])) for k in CORNERS]
    return float(np.mean(vals))


def _fit_and_score(c: dict, train, holdout, campaign, features: list[str]) -> dict:
    from pipeline.learn.train import from_config
    from pipeline.paths import resolve
    from pipeline.stages.evaluate import campaign_report, score_holdout, score_rows, unscorable
    from pipeline.stages.train import load_ranking

    ev = c.get("evaluate") or {}
    est, _ = from_config(c["model"], ranking=load_ranking(resolve(c["paths"]["reports"])))
    t0 = time.perf_counter()
    est.fit(train[features], train["fault_corner"].astype(str).to_numpy(),
            mass_change=train["mass_change"].to_numpy(dtype=float))
    _, r = score_holdout(est, holdout, features, ev)
    ok = ~unscorable(campaign, features, float(ev.get("max_nan_fraction", 0.5)))
    per_config, csum = campaign_report(campaign, score_rows(est, campaign, features), ok)
    return {"fit_rows": len(train), "holdout_macro_f1": r["holdout"]["macro_f1"], "holdout_interval": r["holdout_interval"],
            "holdout_breakdown": r["holdout_breakdown"], "campaign_truth_ranked_first": csum["configs_truth_ranked_first"],
            "campaign": per_config.replace({np.nan: None}).to_dict(orient="records"), "seconds": time.perf_counter() - t0}


def _report(name: str, res: dict) -> None:
    ranks = {int(r["config"]): r["rank_of_truth"] for r in res["campaign"]}
    print(f"{name}: hold-out macro-F1 {res['holdout_macro_f1']:.3f}, campaign {res['campaign_truth_ranked_first']}/9 "
          f"ranked first, ranks {ranks} ({res['seconds']:.0f} s)", flush=True)


def run() -> dict:
    import pandas as pd
    import yaml

    from pipeline.config import compose, to_dict
    from pipeline.learn.features import feature_columns
    from pipeline.paths import repo_root, resolve
    from pipeline.reference.pairing import pair_simulated
    from pipeline.reference.runs import reference_specs
    from pipeline.scenarios import sample_runs
    from pipeline.scenarios.sampler import holdout_config
    from pipeline.stages.evaluate import load_trained, paired_tables
    from pipeline.stages.simulate_reference import drift_range, simulate_table

    base = to_dict(compose(["model=hgb_ref", "paths=paired"]))
    twin = yaml.safe_load((repo_root() / base["campaign"]["twin_table"]).read_text())
    alpha = round(rig_coefficient(twin, base["campaign"]), 4)
    c = to_dict(compose(["model=hgb_ref", "paths=paired", f"scenarios.temperature.alpha_per_c.resatec={alpha}",
                         f"scenarios.n_runs={N_RUNS}", f"scenarios.holdout.n_runs={N_HOLDOUT}"]))
    assert c["model"]["estimator"]["physics"]["alpha_per_c"]["resatec"] == alpha, "the normaliser must follow the scenarios"
    _, meta = load_trained(resolve(base["paths"]["models"]), "hgb_ref")
    shipped_holdout, campaign = paired_tables(resolve(base["paths"]["features"]))
    out: dict = {"alpha_shipped": float(base["scenarios"]["temperature"]["alpha_per_c"]["resatec"]), "alpha_rig": alpha}
    print(f"Resatec coefficient: shipped {out['alpha_shipped']} /degC, rig {alpha} /degC", flush=True)

    # control first: the shipped data's first 2 000 training scenarios and its hold-out
    sim = pd.read_parquet(resolve(base["paths"]["features"]) / "sim.parquet")
    n_scen = N_RUNS // int(base["scenarios"]["repeats"])
    control = sim[(sim["dataset"] == "training") & (sim["error"] == "") & (sim["group"] < n_scen)].reset_index(drop=True)
    out["control"] = _fit_and_score(base, control, shipped_holdout, campaign, meta["features"])
    _report("control (shipped coefficient)", out["control"])

    t0 = time.perf_counter()
    sc, ref = c["scenarios"], c["reference"]
    lim = (float(ref["commissioning_c"]["min"]), float(ref["commissioning_c"]["max"]))
    tests = pd.concat([simulate_table(sample_runs(sc, "training"), c, desc="training"),
                       simulate_table(sample_runs(holdout_config(sc), "holdout"), c, desc="hold-out")], ignore_index=True)
    specs = [s for d in ("training", "holdout")
             for s in reference_specs(sc, d, seed=int(ref["seed"]), commissioning_c=lim, drift=drift_range(ref, d))]
    refs = simulate_table(specs, c, desc="references")
    out["simulate_seconds"] = time.perf_counter() - t0
    out["n_failed"] = int((tests["error"] != "").sum() + (refs["error"] != "").sum())
    ok = tests[tests["error"] == ""].reset_index(drop=True)
    feats = [f for f in feature_columns(ok) if f != "nan_reasons" and f in refs.columns]
    paired, out["pairing"] = pair_simulated(ok, refs, feats)
    features = [f for f in meta["features"] if f in paired.columns]
    out["features_lacking"] = len(meta["features"]) - len(features)
    train = paired[paired["dataset"] == "training"].reset_index(drop=True)
    holdout = paired[paired["dataset"] == "holdout"].reset_index(drop=True)
    out["rig_coefficient"] = _fit_and_score(c, train, holdout, campaign, features)
    _report(f"rig coefficient {alpha}", out["rig_coefficient"])

    ctl, var = out["control"], out["rig_coefficient"]
    c3 = next(r for r in var["campaign"] if r["config"] == 3)["rank_of_truth"]
    out["earns_a_resimulation"] = bool(c3 == 1 and var["campaign_truth_ranked_first"] >= ctl["campaign_truth_ranked_first"]
                                       and var["holdout_macro_f1"] >= ctl["holdout_macro_f1"] - MAX_DROP)
    return out
