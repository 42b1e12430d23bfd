"""The large-holdout study for the reference locator: ``hgb_ref`` on the fresh hold-out of 1 000 scenarios.

The DVC hold-out's 200 scenarios give ``hgb_ref`` 0.912 with a 95 % interval of 0.874-0.942,
which cannot settle issue 8's >= 0.9 either way.  This scores the shipped ``hgb_ref`` and, as
the control, the shipped ``hgb`` on the large-holdout study's as-configured fresh hold-out (the
same 3 000 runs: ``scenarios.holdout``'s ranges, its seed + 1), each fresh scenario with one
commissioning run drawn as the ``simulate_reference`` stage draws the DVC hold-out's
(:func:`pipeline.reference.runs.reference_specs`, seed ``reference.seed + 1``, the hold-out's
mount drift ``reference.drift.holdout``, which is (0, 0) by default: exact records, as the
``hgb_ref`` shipped is trained on).

The reading, fixed before the first figure, is the large-holdout study's: the goal is *met* if
the fresh macro-F1 interval lies wholly at or above 0.9, *missed* if wholly below, *undecided*
otherwise.  The control must reproduce the large-holdout study's 0.898 (the same runs).

``python -m pipeline.bench reference-holdout`` writes ``reports/bench/reference-holdout.json``.
A model study, run by hand; no DVC stage.  About 10 minutes on 2 cores (4 000 runs).
"""

from __future__ import annotations

import copy
import time

GOAL = 0.9


def fresh_scenarios(sc: dict) -> dict:
    """``sc`` whose hold-out is the large-holdout study's fresh one (its run count and seed)."""
    from pipeline.bench.large_holdout import N_RUNS, SEED_OFFSET
    from pipeline.scenarios.sampler import holdout_config

    out = copy.deepcopy(sc)
    out["holdout"] = {**(out.get("holdout") or {}), "n_runs": N_RUNS,
                      "seed": int(holdout_config(sc)["seed"]) + SEED_OFFSET}
    return out


def reading(low: float, high: float, goal: float = GOAL) -> str:
    """``met`` if the interval lies wholly at or above ``goal``, ``missed`` if wholly below, else ``undecided``."""
    return "met" if low >= goal else "missed" if high < goal else "undecided"


def fresh_set(c: dict, drift: tuple[float, float] = (0.0, 0.0)) -> tuple:
    """The fresh hold-out's tests, simulated, and its records' specs (``drift``), not yet simulated.

    ``c`` is the composed config; the records are drawn with seed ``reference.seed + 1``.
    """
    from pipeline.reference.runs import reference_specs
    from pipeline.scenarios import sample_runs
    from pipeline.scenarios.sampler import holdout_config
    from pipeline.stages.simulate_reference import simulate_table

    ref, sc = c["reference"], fresh_scenarios(c["scenarios"])
    lim = ref["commissioning_c"]
    tests = simulate_table(sample_runs(holdout_config(sc), "holdout"), c, desc="fresh hold-out")
    specs = reference_specs(sc, "holdout", seed=int(ref["seed"]) + 1,
                            commissioning_c=(float(lim["min"]), float(lim["max"])), drift=drift)
    return tests, specs


def run() -> dict:
    from pipeline.config import compose, to_dict
    from pipeline.learn.features import feature_columns
    from pipeline.paths import resolve
    from pipeline.reference.pairing import pair_simulated
    from pipeline.stages.evaluate import load_trained, score_holdout
    from pipeline.stages.simulate_reference import drift_range, simulate_table

    c = to_dict(compose([]))
    ev = c.get("evaluate") or {}
    t0 = time.perf_counter()
    tests, specs = fresh_set(c, drift_range(c["reference"], "holdout"))
    refs = simulate_table(specs, c, desc="references")
    out: dict = {"n_runs": len(tests), "n_failed": int((tests["error"] != "").sum()), "n_references": len(refs),
                 "n_references_failed": int((refs["error"] != "").sum()), "simulate_seconds": time.perf_counter() - t0}
    print(f"fresh hold-out: {out['n_runs']} runs ({out['n_failed']} failed), {out['n_references']} references "
          f"({out['n_references_failed']} failed), {out['simulate_seconds']:.0f} s", flush=True)
    ok = tests[tests["error"] == ""].reset_index(drop=True)
    feats = [f for f in feature_columns(ok) if f != "nan_reasons" and f in refs.columns]
    paired, out["pairing"] = pair_simulated(ok, refs, feats)
    models_dir = resolve(c["paths"]["models"])
    for name, table in (("hgb", ok), ("hgb_ref", paired)):
        est, meta = load_trained(models_dir, name)
        _, r = score_holdout(est, table, meta["features"], ev)
        iv = r["holdout_interval"]
        out[name] = {"accuracy": r["holdout"]["accuracy"], "macro_f1": r["holdout"]["macro_f1"], "macro_f1_interval": iv,
                     "per_state_macro_f1": r["holdout_per_state"]["macro_f1"],
                     "recall": {k: v["recall"] for k, v in r["holdout"]["per_class"].items()},
                     "breakdown": r["holdout_breakdown"], "goal": reading(iv["low"], iv["high"])}
        print(f"{name}: macro-F1 {iv['estimate']:.3f} [{iv['low']:.3f}, {iv['high']:.3f}] over {iv['n_groups']} "
              f"scenarios: goal {out[name]['goal']}", flush=True)
    return out
