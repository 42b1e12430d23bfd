"""``screenwatch campaign``: the virtual rig writes configs 1-9 as vendor files + manifest (issue 4)."""

from __future__ import annotations

import logging
from pathlib import Path

from pipeline.config import to_dict
from pipeline.dynamics.config import screen_from_cfg
from pipeline.paths import resolve

log = logging.getLogger(__name__)


def run(cfg) -> Path:
    from pipeline.rig.campaign import generate

    c = to_dict(cfg)
    if "campaign" not in c:
        raise ValueError("config has no 'campaign' group; compose with campaign=default (or +campaign=small)")
    camp = c["campaign"]
    out = resolve(camp.get("out_dir") or c["paths"]["raw"])
    screen = screen_from_cfg(c)
    summary = generate(camp, screen, c["exciter"], out, log=lambda m: (print(m), log.info(m)))
    print(f"campaign {camp.get('name', '')}: {summary['n_files']} files for {summary['n_tests']} tests, "
          f"{summary['bytes'] / 1e6:.1f} MB, in {summary['seconds']:.0f} s (twin {summary['simulate_seconds']:.0f} s)\n"
          f"manifest: {summary['manifest']}")
    return Path(summary["manifest"])
