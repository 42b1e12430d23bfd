"""``screenwatch simulate-dataset`` / DVC stage ``simulate``: the labelled simulated datasets.

Writes ``data/sim/runs.parquet`` (one row per run: labels, nuisances, seed, config hash),
``data/sim/features.parquet`` (the same rows with their features, computed in the same
pass) and ``data/sim/waveforms/`` (canonical measurements of the sensitivity grid and a
sample of training runs).
"""

from __future__ import annotations

import hashlib
import json
import logging
import time
from pathlib import Path

import numpy as np
import pandas as pd

from pipeline.config import to_dict
from pipeline.executors import map_chunks
from pipeline.io.atomic import atomic_path
from pipeline.paths import resolve
from pipeline.presets import load_presets
from pipeline.scenarios import sample_runs, sensitivity_grid, validate_scenarios
from pipeline.scenarios.realise import SimContext, run_chunk
from pipeline.scenarios.sampler import holdout_config

log = logging.getLogger(__name__)


def check_six_dof_presets(sc: dict, presets: dict, screen: dict) -> None:
    """A 6-DOF dataset needs every preset's screen to carry the yaw inertia ``Jz``: say which
    does not before any run starts, rather than failing every one of its runs."""
    for key, node in (("presets", sc), ("sensitivity.presets", sc["sensitivity"])):
        if int(node.get("dofs", 4)) != 6:
            continue
        lacking = [n for n in node["presets"] if (presets[n].get("screen") or screen).get("Jz") is None]
        if lacking:
            raise ValueError(f"scenarios.{'sensitivity.' if '.' in key else ''}dofs=6 needs the yaw inertia Jz "
                             f"(kg m^2) on the screen of preset(s) {lacking}; add Jz to the screen config or use the "
                             "6-DOF calibration (screen=calibrated6/...)")


def config_hash(*nodes) -> str:
    return hashlib.sha256(json.dumps(nodes, sort_keys=True, default=str).encode()).hexdigest()[:16]


def check_softplus_presets(sc: dict, presets: dict) -> None:
    """The softplus Resatec law places its operating point with the preset's static secant
    (``kz_static`` or ``dyn_ratio``, as `screenwatch calibrate` writes them): name a Resatec
    preset without one before any run starts."""
    if sc.get("resatec_law", "linear") != "softplus":
        return
    lacking = []
    for n in sc["presets"]:
        iso = presets[n]["isolator"]
        kinds = {str((o or {}).get("kind", iso.get("kind"))) for o in (iso.get("corners") or {}).values()} | {iso.get("kind")}
        if "resatec" in kinds and not (iso.get("kz_static") or iso.get("dyn_ratio")):
            lacking.append(n)
    if lacking:
        raise ValueError(f"scenarios.resatec_law=softplus needs the static secant (kz_static or dyn_ratio) of Resatec "
                         f"preset(s) {lacking}; use a calibrated preset (calibrated6/...) or resatec_law=linear")


# Settings at these values make the data made before the setting existed: they leave the hash
# (and so the data's name) as it was.
_HASH_NEUTRAL = {"resatec_law": "linear"}


def hashed_scenarios(sc: dict) -> dict:
    """The scenarios node as the data's hash sees it.

    The hash names the data a config produces, so what changes no run is left out: how many
    failures a sweep tolerates, and a setting at its value of :data:`_HASH_NEUTRAL`.
    """
    return {k: v for k, v in sc.items() if k != "max_failed_fraction" and not (k in _HASH_NEUTRAL and v == _HASH_NEUTRAL[k])}


def build_specs(sc: dict):
    """All runs of the job, in a fixed order: sensitivity grid, training, hold-out."""
    specs = sensitivity_grid(sc) + sample_runs(sc, "training") + sample_runs(holdout_config(sc), "holdout")
    ids = [s.run_id for s in specs]
    if len(set(ids)) != len(ids):
        raise RuntimeError("duplicate run ids in the scenario set")
    return specs


def check_failures(table: pd.DataFrame, max_fraction: float) -> str:
    """Refuse a sweep that lost more than ``max_fraction`` of its runs; describe what it lost.

    A failed run keeps its row (labels, nuisances and ``error``; no features) in both tables,
    and the training and evaluation stages skip it, so a handful of failures in a sweep of
    tens of thousands need not sink it, and none of them goes unreported.

    Returns
    -------
    str
        ``""`` when every run succeeded, else one line naming the count and the datasets hit.

    Raises
    ------
    RuntimeError
        When more than ``max_fraction`` of the runs failed.
    """
    failed = table[table["error"] != ""]
    if failed.empty:
        return ""
    where = ", ".join(f"{k} {v}" for k, v in failed["dataset"].value_counts().sort_index().items())
    msg = (f"{len(failed)} of {len(table)} runs failed ({where}; "
           f"scenarios.max_failed_fraction={max_fraction:g}; see 'error' in runs.parquet)")
    if len(failed) > max_fraction * len(table):
        raise RuntimeError(msg)
    return msg


def _write_parquet(df: pd.DataFrame, path: Path) -> None:
    with atomic_path(path) as tmp:
        df.to_parquet(tmp, index=False)


def run(cfg) -> dict:
    c = to_dict(cfg)
    sc = c["scenarios"]
    names = sorted(set(sc["presets"]) | set(sc["sensitivity"]["presets"]))
    presets = load_presets(names)
    validate_scenarios(sc, set(presets))        # before any run starts
    check_six_dof_presets(sc, presets, c["screen"])
    check_softplus_presets(sc, presets)
    specs = build_specs(sc)
    out_dir = resolve(c["paths"]["sim"])
    wave_dir = out_dir / "waveforms"
    wave_dir.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(int(sc["seed"]))
    training = [s.run_id for s in specs if s.dataset == "training"]
    sample = rng.choice(training, size=min(int(sc["waveform_sample"]), len(training)), replace=False)
    keep = frozenset([s.run_id for s in specs if s.dataset == "sensitivity"] + list(sample))
    base = {k: c[k] for k in ("screen", "exciter", "envelope", "sim")}
    ctx = SimContext(base=base, presets=presets, scenarios=sc, features=c["features"])
    chash = config_hash(base, presets, hashed_scenarios(sc), c["features"])
    size = int(sc["chunk_size"])
    chunks = [specs[i:i + size] for i in range(0, len(specs), size)]
    t0 = time.perf_counter()
    print(f"simulating {len(specs)} runs in {len(chunks)} chunks on {c['executor']['kind']} executor")
    results = map_chunks(run_chunk, chunks, c["executor"], args=(ctx, str(wave_dir), keep), desc="simulate")
    seconds = time.perf_counter() - t0
    table = pd.DataFrame([row for chunk in results for row in chunk])
    table["config_hash"] = chash
    failed = table[table["error"] != ""]
    feature_cols = [col for col in table.columns if "." in col]
    runs = table.drop(columns=feature_cols)
    _write_parquet(runs, out_dir / "runs.parquet")
    _write_parquet(table, out_dir / "features.parquet")
    stale = {p.name for p in wave_dir.glob("*.parquet")} - {f"{r}.parquet" for r in keep}
    for name in stale:
        (wave_dir / name).unlink()
    summary = {"n_runs": len(table), "n_failed": int(len(failed)), "seconds": seconds,
               "runs_per_s": len(table) / seconds, "n_waveforms": len(keep), "config_hash": chash,
               "datasets": table["dataset"].value_counts().to_dict(), "failed": failed["run_id"].tolist()}
    _track(c, summary)
    print(f"{len(table)} runs in {seconds:.1f} s ({summary['runs_per_s']:.1f} runs/s); "
          f"{len(failed)} failed; wrote {out_dir / 'runs.parquet'} and {out_dir / 'features.parquet'}")
    for _, row in failed.head(10).iterrows():
        print(f"  failed {row['run_id']}: {row['error']}")
    lost = check_failures(table, float(sc.get("max_failed_fraction", 0.0)))
    if lost:
        log.warning("kept going: %s", lost)
        print(f"kept going: {lost}")
    return summary


def _track(c: dict, summary: dict) -> None:
    import mlflow

    from pipeline.learn.tracking import configure, get_or_create_experiment, log_run_context

    configure(c["tracking"]["uri"])
    exp = get_or_create_experiment("simulate")
    with mlflow.start_run(experiment_id=exp, run_name=f"sweep-{summary['config_hash']}"):
        log_run_context(config={k: c[k] for k in ("screen", "isolator", "exciter", "envelope", "sim",
                                                  "scenarios", "features", "executor")})
        mlflow.log_metrics({k: float(v) for k, v in summary.items() if isinstance(v, (int, float))})
        mlflow.log_dict(summary, "summary.json")
