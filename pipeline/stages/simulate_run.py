"""``screenwatch simulate``: one run of the configured screen, written as a canonical measurement + PNG."""

from __future__ import annotations

import logging
from dataclasses import replace
from pathlib import Path

from pipeline.config import to_dict
from pipeline.dynamics.config import excitation_from_cfg, screen_from_cfg
from pipeline.dynamics.plots import plot_run
from pipeline.dynamics.simulate import simulate_run
from pipeline.io.measurement import write_measurement
from pipeline.paths import resolve

log = logging.getLogger(__name__)


def run(cfg) -> Path:
    c = to_dict(cfg)
    params = screen_from_cfg(c)
    excitation = excitation_from_cfg(c)
    sim = c["sim"]
    excitation = replace(excitation, dofs=int(sim.get("dofs", 4))).validate()
    m = simulate_run(params, excitation, fs=float(sim["fs"]), engine=sim["engine"], nonlinear=bool(sim["nonlinear"]),
                     h=float(c["envelope"].get("h") or 0) or None, outputs=sim.get("outputs", ["acc"]))
    out = resolve(c["out"]) if c.get("out") else resolve(c["paths"]["sim"]) / "single" / f"{params.name}_{params.isolators.name}.parquet"
    write_measurement(m, out)
    png = plot_run(m, out.with_suffix(".png"))
    defl = ", ".join(f"{k} {1000 * v:.1f}" for k, v in m.meta["static_compression_m"].items())
    print(f"wrote {out}\nwrote {png}\nstatic compression [mm]: {defl}")
    log.info("simulated %s with %s: %s", params.name, params.isolators.name, out)
    return out
