"""``screenwatch simulate-reference`` / DVC stage ``simulate_reference``: the commissioning record.

One reference run per scenario of the simulated training and hold-out sets
(:func:`pipeline.reference.runs.reference_specs`), simulated and feature-extracted as the
simulate stage does its runs, written to ``data/reference/runs.parquet`` (the features
stage's table layout).  A failed run is kept with its ``error``; the pairing drops its
scenario's tests and says so.
"""

from __future__ import annotations

import tempfile
import time
from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from pipeline.config import to_dict
from pipeline.io.atomic import atomic_path
from pipeline.paths import resolve


def simulate_table(specs: list, c: dict, desc: str = "simulate") -> pd.DataFrame:
    """Simulate ``specs`` as the simulate stage does; the features stage's table of them."""
    from pipeline.executors import map_chunks
    from pipeline.presets import load_presets
    from pipeline.scenarios.realise import SimContext, run_chunk
    from pipeline.stages.features import sim_table

    sc = c["scenarios"]
    ctx = SimContext(base={k: c[k] for k in ("screen", "exciter", "envelope", "sim")},
                     presets=load_presets(sorted(set(sc["presets"]))), scenarios=sc, features=c["features"])
    size = int(sc["chunk_size"])
    chunks = [specs[i:i + size] for i in range(0, len(specs), size)]
    rows = [r for chunk in map_chunks(run_chunk, chunks, c["executor"], args=(ctx, None, frozenset()), desc=desc)
            for r in chunk]
    with tempfile.TemporaryDirectory() as tmp:
        # through the features stage's own reader, so the table is laid out as the tests' are
        pd.DataFrame(rows).to_parquet(Path(tmp) / "features.parquet", index=False)
        return sim_table(Path(tmp))


def drift_range(ref: dict, dataset: str) -> tuple[float, float]:
    """``reference.drift.<dataset>`` as ``(min, max)``; a dataset it leaves out gets exact records."""
    from pipeline.reference.runs import DATASETS

    drift = ref.get("drift") or {}
    if not isinstance(drift, Mapping):
        raise ValueError(f"reference.drift: expected a mapping of datasets to {{min, max}}, got {drift!r}")
    unknown = sorted(set(drift) - set(DATASETS))
    if unknown:
        # a misspelt dataset would otherwise leave its records exact without a word
        raise ValueError(f"reference.drift: unknown dataset {unknown[0]!r}; expected any of {list(DATASETS)}")
    node = drift.get(dataset)
    if node is None:
        return 0.0, 0.0
    try:
        return float(node["min"]), float(node["max"])
    except (KeyError, TypeError, ValueError) as e:
        raise ValueError(f"reference.drift.{dataset}: expected {{min: <fraction>, max: <fraction>}}, got {node!r}") from e


def run(cfg) -> dict:
    from pipeline.reference.runs import reference_specs

    c = to_dict(cfg)
    ref = c["reference"]
    lim = ref["commissioning_c"]
    specs = [s for d in ref["datasets"]
             for s in reference_specs(c["scenarios"], d, seed=int(ref["seed"]),
                                      commissioning_c=(float(lim["min"]), float(lim["max"])),
                                      drift=drift_range(ref, d))]
    t0 = time.perf_counter()
    table = simulate_table(specs, c, desc="reference")
    out = resolve(c["paths"]["reference"]) / "runs.parquet"
    with atomic_path(out) as tmp:
        table.to_parquet(tmp, index=False)
    failed = table[table["error"] != ""]
    for _, r in failed.head(5).iterrows():
        print(f"simulate-reference: {r['run_id']} failed: {r['error']}")
    print(f"simulate-reference: {len(table)} reference runs ({len(failed)} failed) in "
          f"{time.perf_counter() - t0:.0f} s; wrote {out}")
    return {"n_runs": len(table), "n_failed": len(failed)}
