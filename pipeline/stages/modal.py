"""``screenwatch modal``: the modal table of the configured screen (``format=json`` for scripts)."""

from __future__ import annotations

import json

from pipeline.config import to_dict
from pipeline.dynamics.config import screen_from_cfg
from pipeline.dynamics.modal import format_modes, modal_analysis


def run(cfg) -> list[dict]:
    c = to_dict(cfg)
    params = screen_from_cfg(c)
    modes = modal_analysis(params)
    fmt = c.get("format", "table")
    if fmt == "json":
        print(json.dumps([{"dof": m.dof, "freq_hz": round(m.freq_hz, 6), "damping_ratio": round(m.damping_ratio, 6)}
                          for m in modes]))
    elif fmt == "table":
        print(f"{params.name} with {params.isolators.name} isolators")
        print(format_modes(modes))
    else:
        raise ValueError(f"format must be 'table' or 'json', got {fmt!r}")
    return [m.as_dict() for m in modes]
