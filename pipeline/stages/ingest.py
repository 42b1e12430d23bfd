"""``screenwatch ingest`` / DVC stage ``ingest``: vendor files -> canonical measurements."""

from __future__ import annotations

import json

from pipeline.config import to_dict
from pipeline.io.atomic import write_text
from pipeline.io.config import IngestConfig
from pipeline.io.ingest import ingest
from pipeline.paths import resolve


def run(cfg) -> dict:
    c = to_dict(cfg)
    node = dict(c["ingest"])
    manifest = resolve(node.pop("manifest"))
    out_dir = resolve(node.pop("out_dir"))
    report = ingest(manifest, out_dir, IngestConfig.from_dict({**node, "manifest": str(manifest), "out_dir": str(out_dir)}))
    d = report.to_dict()
    # no wall-clock time in the stage's output: it would change data/measurements' hash on every rerun
    summary = {"n_files": d["n_files"], "n_refused": d["n_refused"], "n_measurements": d["n_measurements"]}
    write_text(out_dir / "ingest_summary.json", json.dumps(summary, indent=2) + "\n")
    print(f"ingest: {summary['n_measurements']} measurements from {summary['n_files']} files in "
          f"{d['seconds']:.1f} s; {summary['n_refused']} refused; report: {out_dir / 'ingest_report.md'}")
    for r in d["refused"][:20]:
        where = f"{r['path']}:{r['line']}" if r.get("line") else r["path"]
        print(f"  refused {where}: {r['problem']}")
    if not report.ok:
        raise SystemExit(1)
    return summary
