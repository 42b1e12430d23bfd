"""Sweep throughput: simulate + features per run, on one worker and on the process pool.

Prints runs per second per core and the projected time of a 5 000-run training set on
this machine's cores (goal: under 10 minutes on 2 cores).
"""

from __future__ import annotations

import os
import time

from threadpoolctl import threadpool_limits

from pipeline.config import compose, to_dict
from pipeline.executors import map_chunks
from pipeline.scenarios import sample_runs
from pipeline.scenarios.realise import SimContext, run_chunk
from pipeline.presets import load_presets


def run(n_runs: int = 200) -> dict:
    cfg = to_dict(compose([]))
    sc = dict(cfg["scenarios"], n_runs=n_runs)
    specs = sample_runs(sc)
    ctx = SimContext(base={k: cfg[k] for k in ("screen", "exciter", "envelope", "sim")},
                     presets=load_presets(sc["presets"]), scenarios=sc, features=cfg["features"])
    cores = os.cpu_count() or 1
    one = specs[: n_runs // 4]
    with threadpool_limits(1):
        run_chunk(specs[:2], ctx)                                   # warm imports and caches
        t0 = time.perf_counter()
        rows = run_chunk(one, ctx)
        t_one = time.perf_counter() - t0
    # Process start-up and imports are part of the pool's time, as in a real sweep.
    chunks = [specs[i:i + 25] for i in range(0, len(specs), 25)]
    t0 = time.perf_counter()
    map_chunks(run_chunk, chunks, {"kind": "local", "n_workers": cores}, args=(ctx,), progress=False)
    t_pool = time.perf_counter() - t0
    failed = sum(1 for r in rows if r["error"])
    per_core = len(one) / t_one
    result = {
        "n_runs": n_runs, "envelope_s": cfg["envelope"]["duration"], "cores": cores,
        "runs_per_s_per_core": per_core, "runs_per_s_pool": n_runs / t_pool,
        "seconds_per_run_one_core": t_one / len(one),
        "projected_5000_runs_min": 5000 / (n_runs / t_pool) / 60.0,
        "failed": failed,
        "goal_5000_under_10_min": 5000 / (n_runs / t_pool) < 600,
    }
    print(f"simulate + features, {n_runs} runs of {cfg['envelope']['duration']:.0f} s:")
    print(f"  one core: {per_core:.2f} runs/s ({1000 * t_one / len(one):.0f} ms/run, {len(one)} runs)")
    print(f"  pool of {cores}: {n_runs / t_pool:.2f} runs/s -> 5000 runs in {result['projected_5000_runs_min']:.1f} min")
    return result
