"""The hold-out study: how precise the 600-test figure is, and what limits the small faults.

Issue 8 asks for macro-F1 >= 0.9 on the simulated hold-out, and the trees read 0.893 on
its 600 tests.  Those are 200 scenarios of 3 repeats, so the figure's sampling error is
that of 200 draws, not 600.  This study answers two questions, with the shipped models
(``models/<name>/model.joblib``, not refitted) and without touching the DVC hold-out:

1. **Precision.**  A grouped bootstrap interval (:func:`~pipeline.stages.evaluate.grouped_interval`)
   of the DVC hold-out's macro-F1, and the same models on a fresh hold-out five times its size:
   the configured hold-out ranges (``scenarios.holdout``), a seed the DVC hold-out does not use.
2. **What limits the small faults.**  The same fresh scenarios re-simulated with one nuisance
   taken out at a time, every other draw (seeds, faults, build-up, temperatures, speed, phases)
   kept, so each variant is paired with the first:

   - ``no_noise``: no sensor noise (``noise_rms`` 0);
   - ``no_scatter``: the healthy isolators all at their nominal stiffness (the 2 % corner scatter off);
   - ``no_cg_shift``: the build-up centred on the screen's CG (no CG shift);
   - ``none_of_these``: all three off.

   The models were trained with these nuisances on; a variant scores rows that lie inside the
   training distribution's limits (zero scatter, zero shift) or just past them (no noise), so a
   variant that lifts the small faults says that nuisance hides them from these models.

The reading, fixed before the fresh set's first figure: issue 8's hold-out goal is *met* if the
fresh set's macro-F1 interval lies wholly at or above 0.9, *missed* if it lies wholly below, and
*undecided* otherwise.  A nuisance hides the small faults if taking it out lifts the trees'
8-10 % bin by more than that bin's own sampling error (two binomial standard errors).

``python -m pipeline.bench large-holdout`` writes ``reports/bench/large-holdout.json``.  A model
study, run by hand like the benchmarks; no DVC stage.  About 30 minutes on 2 cores (5 × 3 000 runs).
"""

from __future__ import annotations

import dataclasses
import time

import pandas as pd

#: Runs of the fresh hold-out (scenarios of ``scenarios.repeats`` runs each).
N_RUNS = 3000
#: Added to the configured hold-out seed, so that no scenario repeats the DVC hold-out's.
SEED_OFFSET = 1
#: Variant name -> what it takes out of each run (``dataclasses.replace`` keywords).
VARIANTS: dict[str, dict] = {
    "as_configured": {},
    "no_noise": {"noise_rms": 0.0},
    "no_scatter": {"scatter": (0.0, 0.0, 0.0, 0.0)},
    "no_cg_shift": {"cg_shift_x": 0.0, "cg_shift_z": 0.0},
    "none_of_these": {"noise_rms": 0.0, "scatter": (0.0, 0.0, 0.0, 0.0), "cg_shift_x": 0.0, "cg_shift_z": 0.0},
}
MODELS = ("hgb", "mlp", "svm")


def fresh_specs(sc: dict, n_runs: int | None = None, seed_offset: int | None = None) -> list:
    """The fresh hold-out's runs: ``scenarios.holdout``'s ranges, ``n_runs`` runs (default
    :data:`N_RUNS`), its seed plus ``seed_offset`` (default :data:`SEED_OFFSET`)."""
    from pipeline.scenarios import sample_runs
    from pipeline.scenarios.sampler import holdout_config

    ho = holdout_config(sc)
    ho["n_runs"] = int(N_RUNS if n_runs is None else n_runs)
    ho["seed"] = int(ho["seed"]) + int(SEED_OFFSET if seed_offset is None else seed_offset)
    return sample_runs(ho, "holdout")


def score_models(table: pd.DataFrame, models: dict, ev: dict) -> dict:
    """Each model's macro-F1 (with its grouped interval), per-state figures and breakdown on ``table``,
    scored as ``evaluate`` scores the DVC hold-out (:func:`~pipeline.stages.evaluate.score_holdout`)."""
    from pipeline.stages.evaluate import score_holdout

    ok = table[table["error"] == ""].reset_index(drop=True)
    out: dict = {"n_runs": len(table), "n_failed": int((table["error"] != "").sum())}
    for name, (est, features) in models.items():
        _, r = score_holdout(est, ok, features, ev)
        m = r["holdout"]
        out[name] = {"accuracy": m["accuracy"], "macro_f1": m["macro_f1"], "macro_f1_interval": r["holdout_interval"],
                     "per_state_macro_f1": r["holdout_per_state"]["macro_f1"],
                     "recall": {k: v["recall"] for k, v in m["per_class"].items()},
                     "breakdown": r["holdout_breakdown"]}
    return out


def _line(variant: str, res: dict) -> str:
    parts = []
    for name in MODELS:
        if name in res:
            iv = res[name]["macro_f1_interval"]
            small = res[name]["breakdown"].get("fault_size", [{}])[0].get("accuracy")
            parts.append(f"{name} {res[name]['macro_f1']:.3f} [{iv['low']:.3f}, {iv['high']:.3f}]"
                         + ("" if small is None else f" (8-10 %: {small:.2f})"))
    return f"{variant}: " + "; ".join(parts)


def run() -> dict:
    from pipeline.config import compose, to_dict
    from pipeline.paths import resolve
    from pipeline.stages.evaluate import load_trained, score_holdout
    from pipeline.stages.simulate_reference import simulate_table

    c = to_dict(compose([]))
    ev = c.get("evaluate") or {}
    models_dir = resolve(c["paths"]["models"])
    models = {}
    for name in MODELS:
        if (models_dir / name / "model.joblib").exists():
            est, meta = load_trained(models_dir, name)
            models[name] = (est, meta["features"])
    if not models:
        raise FileNotFoundError(f"no trained model under {models_dir} (run `dvc repro` first)")

    sim = pd.read_parquet(resolve(c["paths"]["features"]) / "sim.parquet")
    dvc_ho = sim[(sim["dataset"] == "holdout") & (sim["error"] == "")].reset_index(drop=True)
    out: dict = {"n_runs": N_RUNS, "seed": int(c["scenarios"]["holdout"]["seed"]) + SEED_OFFSET, "dvc_holdout": {}}
    for name, (est, features) in models.items():
        out["dvc_holdout"][name] = score_holdout(est, dvc_ho, features, ev)[1]["holdout_interval"]
        iv = out["dvc_holdout"][name]
        print(f"DVC hold-out {name}: {iv['estimate']:.3f} [{iv['low']:.3f}, {iv['high']:.3f}] "
              f"over {iv['n_groups']} states", flush=True)

    specs = fresh_specs(c["scenarios"])
    out["variants"] = {}
    for variant, change in VARIANTS.items():
        t0 = time.perf_counter()
        table = simulate_table([dataclasses.replace(s, **change) for s in specs], c, desc="large-holdout")
        res = score_models(table, models, ev)
        res["seconds"] = time.perf_counter() - t0
        out["variants"][variant] = res
        print(_line(variant, res) + f"  ({res['seconds']:.0f} s)", flush=True)
    base = out["variants"]["as_configured"]
    out["gain_over_as_configured"] = {
        v: {name: {"macro_f1": r[name]["macro_f1"] - base[name]["macro_f1"],
                   "by_fault_size": [None if a["accuracy"] is None or b["accuracy"] is None else a["accuracy"] - b["accuracy"]
                                     for a, b in zip(r[name]["breakdown"]["fault_size"], base[name]["breakdown"]["fault_size"])]}
            for name in models}
        for v, r in out["variants"].items() if v != "as_configured"}
    return out
