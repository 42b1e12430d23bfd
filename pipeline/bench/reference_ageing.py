"""The ageing study: how much of ``hgb_ref``'s gain is left when the mounts drift after commissioning.

``hgb_ref`` was trained and scored with the best case of a commissioning record: the record's
healthy mounts are exactly the test's (:mod:`pipeline.reference.runs`).  Real mounts settle,
take a compression set and age between commissioning and a test, each corner by its own
amount, so part of the change a test shows since its record is not a fault.  This study
scores the shipped ``hgb_ref`` (not refitted) on the reference-holdout study's fresh hold-out
(the same 3 000 tests, :mod:`pipeline.bench.reference_holdout`) against records whose mounts
differ from the test's healthy mounts by a per-corner drift ``sigma * z``: ``z`` one standard
normal draw per corner and record (seed ``reference.seed + 2``), the same ``z`` at every
``sigma``, so the levels are paired; the drift is added to the record's healthy scatter, so it
moves the vertical and horizontal stiffness alike.  ``sigma`` 0 is the reference-holdout
study's exact records (as it drew them at 5b39285); with the ``hgb_ref`` shipped then, trained on
exact records, it must reproduce that study's 0.909.  Rerun on an ``hgb_ref`` trained with
drifting records (``reference.drift``), the same levels show what robustness costs it.  The control is the shipped ``hgb``, which
reads no record, on the same tests.

The reading, fixed before the first figure: at each ``sigma`` the gain is ``hgb_ref``'s macro-F1
minus ``hgb``'s on the same tests, with a 95 % interval that resamples whole scenarios for both
models at once.  The gain *holds* at ``sigma`` if its interval lies above 0, is *lost* if it lies
below 0, and is *undecided* otherwise; the break-even drift is the smallest ``sigma`` at which it
does not hold.  The issue-8 reading of ``hgb_ref`` alone (``met`` / ``missed`` / ``undecided``
against 0.9) is reported beside it.

The ship rule for the ``hgb_ref`` trained on drifting records, fixed before this study's rerun on it
(though after that model's DVC hold-out, 0.901, and campaign, 7 of 9, had been seen; the rule leaves
both out): it replaces the one trained on exact records if its gain over ``hgb`` is not *lost* at any
level; otherwise ``reference.drift`` goes back to exact records and the README says that
``hgb_ref`` needs a fresh record.  The campaign is no part of the rule.

``python -m pipeline.bench reference-ageing`` writes ``reports/bench/reference-ageing.json``.
A model study, run by hand; no DVC stage.  About 15 minutes on 2 cores (3 000 tests, 4 x 1 000 records: 909 s and 865 s).
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

#: Per-corner drift of the mounts between commissioning and a test, 1 sigma (fraction of stiffness).
SIGMAS = (0.0, 0.01, 0.02, 0.04)
#: Added to ``reference.seed`` for the drift draws (+1 draws the fresh hold-out's records).
DRIFT_SEED_OFFSET = 2


def aged(specs: list, sigma: float, z: np.ndarray) -> list:
    """``specs`` with ``sigma * z[i]`` added to record ``i``'s healthy scatter, shape of ``z`` (n, 4)."""
    if np.shape(z) != (len(specs), 4):
        raise ValueError(f"z has shape {np.shape(z)}; expected ({len(specs)}, 4), one row per record")
    return [dataclasses.replace(s, scatter=tuple(float(a + sigma * b) for a, b in zip(s.scatter, zi, strict=True)))
            for s, zi in zip(specs, z, strict=True)]


def gain_interval(y_true, pred_a, pred_b, groups, confidence: float = 0.95, n_resamples: int = 2000,
                  seed: int = 0) -> dict:
    """Percentile bootstrap interval of macro-F1(``pred_a``) - macro-F1(``pred_b``), resampling whole groups."""
    from scipy.stats import bootstrap
    from sklearn.metrics import f1_score

    truth, a, b = (np.asarray([str(v) for v in x], dtype=object) for x in (y_true, pred_a, pred_b))
    _, inverse = np.unique(np.asarray(groups), return_inverse=True)
    rows = np.split(np.argsort(inverse, kind="stable"), np.cumsum(np.bincount(inverse))[:-1])
    labels = sorted(set(truth) | set(a) | set(b))

    def stat(idx):
        r = np.concatenate([rows[int(i)] for i in idx])
        f = [f1_score(truth[r], p[r], labels=labels, average="macro", zero_division=0) for p in (a, b)]
        return float(f[0] - f[1])

    res = bootstrap((np.arange(len(rows)),), stat, vectorized=False, n_resamples=n_resamples,
                    confidence_level=confidence, method="percentile", rng=np.random.default_rng(seed))
    return {"estimate": stat(np.arange(len(rows))), "low": float(res.confidence_interval.low),
            "high": float(res.confidence_interval.high), "confidence": confidence, "n_groups": len(rows),
            "n_resamples": n_resamples}


def gain_reading(low: float, high: float) -> str:
    """``holds`` if the gain's interval lies above 0, ``lost`` if below, else ``undecided``."""
    return "holds" if low > 0 else "lost" if high < 0 else "undecided"


def run() -> dict:
    from pipeline.bench.reference_holdout import fresh_set, reading
    from pipeline.config import compose, to_dict
    from pipeline.learn.features import feature_columns
    from pipeline.paths import resolve
    from pipeline.reference.pairing import pair_simulated
    from pipeline.stages.evaluate import load_trained, score_holdout, score_rows
    from pipeline.stages.simulate_reference import simulate_table

    c = to_dict(compose([]))
    ev = c.get("evaluate") or {}
    t0 = time.perf_counter()
    tests, base = fresh_set(c)         # exact records: the drift is this study's own
    ok = tests[tests["error"] == ""].reset_index(drop=True)
    z = np.random.default_rng(int(c["reference"]["seed"]) + DRIFT_SEED_OFFSET).standard_normal((len(base), 4))
    models_dir = resolve(c["paths"]["models"])
    model = {n: load_trained(models_dir, n) for n in ("hgb", "hgb_ref")}
    control = score_rows(model["hgb"][0], ok, model["hgb"][1]["features"])["fault_corner"]
    _, r = score_holdout(model["hgb"][0], ok, model["hgb"][1]["features"], ev)
    out: dict = {"n_runs": len(tests), "n_failed": int((tests["error"] != "").sum()), "sigmas": list(SIGMAS),
                 "hgb": {"macro_f1_interval": r["holdout_interval"]}, "levels": {}}
    print(f"fresh hold-out: {len(tests)} runs ({out['n_failed']} failed); hgb {r['holdout']['macro_f1']:.3f}", flush=True)
    for sigma in SIGMAS:
        refs = simulate_table(aged(base, sigma, z), c, desc=f"records, drift {sigma:.0%}")
        feats = [f for f in feature_columns(ok) if f != "nan_reasons" and f in refs.columns]
        paired, pairing = pair_simulated(ok, refs, feats)
        est, meta = model["hgb_ref"]
        pred, r = score_holdout(est, paired, meta["features"], ev)
        # a test whose record failed is dropped from both models' scores, so the gain compares like with like
        both = control.set_axis(ok["run_id"]).loc[paired["run_id"]].to_numpy()
        g = gain_interval(paired["fault_corner"].astype(str), pred["fault_corner"], both, paired["group"],
                          **(ev.get("interval") or {}))
        iv = r["holdout_interval"]
        level = {"n_references_failed": int((refs["error"] != "").sum()), "pairing": pairing,
                 "macro_f1_interval": iv, "goal": reading(iv["low"], iv["high"]),
                 "gain": g, "gain_reading": gain_reading(g["low"], g["high"]),
                 "recall": {k: v["recall"] for k, v in r["holdout"]["per_class"].items()},
                 "breakdown": r["holdout_breakdown"]}
        out["levels"][f"{sigma:g}"] = level
        print(f"drift {sigma:.0%}: hgb_ref {iv['estimate']:.3f} [{iv['low']:.3f}, {iv['high']:.3f}], gain "
              f"{g['estimate']:+.3f} [{g['low']:+.3f}, {g['high']:+.3f}]: {level['gain_reading']}", flush=True)
    not_holding = [s for s in SIGMAS if out["levels"][f"{s:g}"]["gain_reading"] != "holds"]
    out["break_even_sigma"] = min(not_holding) if not_holding else None
    out["seconds"] = time.perf_counter() - t0
    return out
