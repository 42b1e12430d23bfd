"""``screenwatch plot-features plot.inputs=[...]``: the feature picture of tests, on request.

One PNG per canonical measurement: PSDs with the kept peaks' prominences and half-power
widths (thesis Figure 75), the polar orbits (Figure 76b) and, for a hammer record, the
stabilisation diagram.
"""

from __future__ import annotations

from pathlib import Path

from pipeline.config import to_dict
from pipeline.features.config import FeatureConfig
from pipeline.features.plots import plot_test
from pipeline.io.measurement import read_measurement
from pipeline.paths import resolve


def run(cfg) -> list[Path]:
    c = to_dict(cfg)
    node = c.get("plot") or {}
    inputs = [resolve(p) for p in node.get("inputs") or []]
    if not inputs:
        raise ValueError("plot.inputs is empty: give canonical measurements, e.g. "
                         "plot.inputs=[data/measurements/c2_cold_operational_r1_ICP.parquet]")
    out_dir = resolve(node.get("out_dir") or Path(c["paths"]["reports"]) / "features")
    fcfg = FeatureConfig.from_dict(c["features"])
    written, failed = [], []
    for p in inputs:
        try:
            written.append(plot_test(read_measurement(p), out_dir / f"{p.stem}.png", fcfg))
            print(f"wrote {written[-1]}")
        except Exception as exc:  # noqa: BLE001 - the batch goes on, the failure is reported
            failed.append(p)
            print(f"  {p}: {exc}")
    if failed:
        raise SystemExit(1)
    return written
