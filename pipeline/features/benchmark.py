"""Time the feature extraction of one 110 s test at 1200 Hz on one core (a benchmark,
not a test; the lead wires it into ``python -m pipeline.bench features``)."""

from __future__ import annotations

import json
import os
import platform
import time
from pathlib import Path

import numpy as np


def run_benchmark(repeats: int = 30, out: str | os.PathLike | None = None) -> dict:
    """Median and best wall time of :func:`~pipeline.features.extract.extract_features`.

    The input is :func:`~pipeline.features.synthetic.synthetic_test` (110 s, 8 channels
    + 2 rpm, float32 like a canonical measurement read from Parquet).  FFTs run single
    threaded (scipy.fft's default ``workers=1``), so the figure is one core's.

    Parameters
    ----------
    repeats : int
        Timed calls after one warm-up call.
    out : path, optional
        Also write the result as JSON there (e.g. ``reports/bench/features.json``).

    Returns
    -------
    dict
        ``median_ms``, ``best_ms``, ``p90_ms``, ``cpu_median_ms``, ``budget_ms`` (50),
        ``within_budget`` (median wall time),
        ``n_features``, ``duration_s``, ``fs``, ``repeats``, ``python``, ``machine``.
    """
    from pipeline.features.config import FeatureConfig
    from pipeline.features.extract import extract_features
    from pipeline.features.synthetic import synthetic_test

    cfg = FeatureConfig()
    m = synthetic_test(110.0, cfg.fs)
    m.data = m.data.astype(np.float32)
    res = extract_features(m, cfg)
    times, cpu = [], []
    for _ in range(repeats):
        c0, t0 = time.process_time(), time.perf_counter()
        extract_features(m, cfg)
        times.append((time.perf_counter() - t0) * 1e3)
        cpu.append((time.process_time() - c0) * 1e3)
    t = np.asarray(times)
    result = {
        "what": f"features of one 110 s test at 1200 Hz ({len(res.values)} with the defaults: 364 PSD, 12 orbit, "
                f"36 coast FDD), one core",
        "median_ms": float(np.median(t)),
        "best_ms": float(t.min()),
        "p90_ms": float(np.percentile(t, 90)),
        # CPU time of this process: what one core spends, less inflated by other load.
        "cpu_median_ms": float(np.median(cpu)),
        "budget_ms": 50.0,
        "within_budget": bool(np.median(t) < 50.0),
        "n_features": len(res.values),
        "duration_s": 110.0,
        "fs": cfg.fs,
        "repeats": repeats,
        "python": platform.python_version(),
        "machine": platform.processor() or platform.machine(),
    }
    if out is not None:
        from pipeline.io.atomic import write_text

        write_text(Path(out), json.dumps(result, indent=1))
    return result


if __name__ == "__main__":  # pragma: no cover
    print(json.dumps(run_benchmark(), indent=1))
