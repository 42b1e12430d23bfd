"""What the training-model variant studies share: a reduced paired set simulated under overrides, its
control from the shipped data, and the fit and scoring of ``hgb_ref`` on both.

A variant is the composed config with some overrides (the Resatec's heat coefficient, its force
law): 6 000 training runs, their 600-run hold-out and one commissioning run per scenario are
simulated and paired as the ``simulate``, ``simulate_reference`` and ``pair_reference`` stages
would, ``hgb_ref`` is fitted as configured, and scored on its own hold-out and on the campaign.
The control is the same 2 000 scenarios as shipped (``sample_runs`` draws scenario by scenario,
so the first 6 000 training runs of the paired table are the same draws) and the shipped
hold-out, fitted the same way.  A variant's hold-out has its own physics, so the two hold-out
figures compare only loosely.
"""

from __future__ import annotations

import time

import numpy as np

N_RUNS = 6000
N_HOLDOUT = 600
MAX_DROP = 0.01
BASE = ("model=hgb_ref", "paths=paired")


def configured_model(c: dict):
    """The composed ``model`` as the train stage builds it (with the sensitivity ranking), unfitted."""
    from pipeline.learn.train import from_config
    from pipeline.paths import resolve
    from pipeline.stages.train import load_ranking

    return from_config(c["model"], ranking=load_ranking(resolve(c["paths"]["reports"])))[0]


def fit_and_score(c: dict, train, holdout, campaign, features: list[str], est=None) -> dict:
    """Fit ``est`` (default: :func:`configured_model`) on ``train`` and score it on ``holdout`` and
    ``campaign`` as ``evaluate`` does."""
    from pipeline.stages.evaluate import campaign_report, score_holdout, score_rows, unscorable

    ev = c.get("evaluate") or {}
    est = configured_model(c) if est is None else est
    t0 = time.perf_counter()
    est.fit(train[features], train["fault_corner"].astype(str).to_numpy(),
            mass_change=train["mass_change"].to_numpy(dtype=float))
    _, r = score_holdout(est, holdout, features, ev)
    ok = ~unscorable(campaign, features, float(ev.get("max_nan_fraction", 0.5)))
    per_config, csum = campaign_report(campaign, score_rows(est, campaign, features), ok)
    return {"fit_rows": len(train), "holdout_macro_f1": r["holdout"]["macro_f1"], "holdout_interval": r["holdout_interval"],
            "holdout_breakdown": r["holdout_breakdown"], "campaign_truth_ranked_first": csum["configs_truth_ranked_first"],
            "campaign": per_config.replace({np.nan: None}).to_dict(orient="records"), "seconds": time.perf_counter() - t0}


def report(name: str, res: dict) -> None:
    ranks = {int(r["config"]): r["rank_of_truth"] for r in res["campaign"]}
    print(f"{name}: hold-out macro-F1 {res['holdout_macro_f1']:.3f}, campaign {res['campaign_truth_ranked_first']}/9 "
          f"ranked first, ranks {ranks} ({res['seconds']:.0f} s)", flush=True)



def control(base: dict, meta: dict) -> tuple[dict, object]:
    """``fit_and_score`` on the shipped data's first ``N_RUNS`` training runs and its hold-out; also the
    paired campaign table, which every variant is scored on."""
    import pandas as pd

    from pipeline.paths import resolve
    from pipeline.stages.evaluate import paired_tables

    holdout, campaign = paired_tables(resolve(base["paths"]["features"]))
    sim = pd.read_parquet(resolve(base["paths"]["features"]) / "sim.parquet")
    n_scen = N_RUNS // int(base["scenarios"]["repeats"])
    rows = sim[(sim["dataset"] == "training") & (sim["error"] == "") & (sim["group"] < n_scen)].reset_index(drop=True)
    return fit_and_score(base, rows, holdout, campaign, meta["features"]), campaign


def variant(overrides, meta: dict, campaign, est=None) -> tuple[dict, dict]:
    """Simulate, pair, fit and score the variant ``overrides``; ``(result, its composed config)``.
    ``est`` (default: :func:`configured_model`) is fitted in place, so a caller keeps the fit."""
    import pandas as pd

    from pipeline.config import compose, to_dict
    from pipeline.learn.features import feature_columns
    from pipeline.reference.pairing import pair_simulated
    from pipeline.reference.runs import reference_specs
    from pipeline.scenarios import sample_runs
    from pipeline.scenarios.sampler import holdout_config
    from pipeline.stages.simulate_reference import drift_range, simulate_table

    c = to_dict(compose([*BASE, *overrides, f"scenarios.n_runs={N_RUNS}", f"scenarios.holdout.n_runs={N_HOLDOUT}"]))
    t0 = time.perf_counter()
    sc, ref = c["scenarios"], c["reference"]
    lim = (float(ref["commissioning_c"]["min"]), float(ref["commissioning_c"]["max"]))
    tests = pd.concat([simulate_table(sample_runs(sc, "training"), c, desc="training"),
                       simulate_table(sample_runs(holdout_config(sc), "holdout"), c, desc="hold-out")], ignore_index=True)
    specs = [s for d in ("training", "holdout")
             for s in reference_specs(sc, d, seed=int(ref["seed"]), commissioning_c=lim, drift=drift_range(ref, d))]
    refs = simulate_table(specs, c, desc="references")
    info: dict = {"overrides": list(overrides), "simulate_seconds": time.perf_counter() - t0,
                  "n_failed": int((tests["error"] != "").sum() + (refs["error"] != "").sum())}
    ok = tests[tests["error"] == ""].reset_index(drop=True)
    feats = [f for f in feature_columns(ok) if f != "nan_reasons" and f in refs.columns]
    paired, info["pairing"] = pair_simulated(ok, refs, feats)
    features = [f for f in meta["features"] if f in paired.columns]
    info["features_lacking"] = len(meta["features"]) - len(features)
    train = paired[paired["dataset"] == "training"].reset_index(drop=True)
    holdout = paired[paired["dataset"] == "holdout"].reset_index(drop=True)
    return {**info, **fit_and_score(c, train, holdout, campaign, features, est)}, c


def earns(ctl: dict, var: dict) -> bool:
    """The variant studies' rule: config 3's truth first, no fewer configs' truth first than the
    control, and a hold-out macro-F1 at most ``MAX_DROP`` below the control's."""
    c3 = next(r for r in var["campaign"] if r["config"] == 3)["rank_of_truth"]
    return bool(c3 == 1 and var["campaign_truth_ranked_first"] >= ctl["campaign_truth_ranked_first"]
                and var["holdout_macro_f1"] >= ctl["holdout_macro_f1"] - MAX_DROP)
