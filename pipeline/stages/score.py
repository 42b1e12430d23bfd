"""``screenwatch score``: predictions table + report for new test measurements.

``screenwatch score score.inputs=[a.parquet,b.parquet] score.model=models:/isolator-locator@hgb``
or, through :func:`parse_score_args`, ``screenwatch score a.parquet raw/manifest.yaml --model
models/svm --out reports/score``.  Every input gets a row; when any row is ``error`` (or
``unscorable``, unless ``score.fail_on_unscorable=false``) the outputs are still written and
the command exits 1.
"""

from __future__ import annotations

import logging
import os
import re
from pathlib import Path
from typing import Any, Sequence

from pipeline.config import to_dict
from pipeline.paths import resolve

log = logging.getLogger(__name__)

USAGE = ("usage: screenwatch score PATH... [--model URI|PATH] [--out DIR] [--plots true|false|N] "
         "[--reference PATH ...] [key=value ...]")
_OVERRIDE = re.compile(r"^[+~]{0,2}[A-Za-z_][\w.@/-]*=")
_OPTIONS = {"--model": "score.model", "-m": "score.model", "--out": "score.out_dir", "-o": "score.out_dir",
            "--plots": "score.plots", "--workers": "score.workers",
            "--reference": "score.reference", "-r": "score.reference"}  # fmt: skip


def _quote(value: str) -> str:
    """A Hydra override value that stays one string whatever it holds (spaces, commas, =)."""
    # Hydra unescapes only backslashes that precede a quote (or end the string).
    s = re.sub(r"(\\+)('|$)", lambda m: m.group(1) * 2 + m.group(2), str(value))
    return "'" + s.replace("'", "\\'") + "'"


def parse_score_args(argv: Sequence[str]) -> list[str]:
    """Turn ``PATH... [--model URI] [--out DIR] [key=value ...]`` into Hydra overrides.

    Positional paths become ``score.inputs=[...]`` (an existing relative path is made
    absolute against the current directory, as a shell user means it); ``--model`` /
    ``-m`` becomes ``score.model=...``, ``--out`` / ``-o`` ``score.out_dir=...``,
    ``--plots`` ``score.plots=...``, each ``--reference`` / ``-r`` one path of
    ``score.reference=[...]`` (the screen's commissioning tests); ``key=value`` arguments (that are not existing files)
    pass through unchanged, and everything after ``--`` is a path.

    Examples
    --------
    >>> parse_score_args(["a.parquet", "--model", "models:/isolator-locator@hgb"])  # doctest: +SKIP
    ["score.inputs=['/cwd/a.parquet']", "score.model='models:/isolator-locator@hgb'"]

    Raises
    ------
    ValueError
        On an unknown ``--option`` or an option without its value.
    """
    paths: list[str] = []
    out: list[str] = []
    opts: dict[str, str] = {}
    refs: list[str] = []
    args = list(argv)
    i = 0
    only_paths = False
    while i < len(args):
        a = args[i]
        i += 1
        if only_paths:
            paths.append(a)
        elif a == "--":
            only_paths = True
        elif a.split("=", 1)[0] in _OPTIONS and a.startswith("-"):
            key, eq, val = a.partition("=")
            if not eq:
                if i >= len(args):
                    raise ValueError(f"{key} needs a value\n{USAGE}")
                val = args[i]
                i += 1
            if _OPTIONS[key] == "score.reference":
                refs.append(val)
            else:
                opts[_OPTIONS[key]] = val
        elif a.startswith("-") and a != "-" and not os.path.exists(a):
            raise ValueError(f"unknown option {a!r}\n{USAGE}")
        elif _OVERRIDE.match(a) and not os.path.exists(a):
            out.append(a)
        else:
            paths.append(a)
    def listed(key: str, given: list[str]) -> str:
        absed = [str(Path(p).resolve()) if not os.path.isabs(p) and os.path.exists(p) else p for p in given]
        return f"{key}=[" + ",".join(_quote(p) for p in absed) + "]"

    if paths:
        out.insert(0, listed("score.inputs", paths))
    if refs:
        out.append(listed("score.reference", refs))
    for key, val in opts.items():
        if key in ("score.model", "score.out_dir") and not re.match(r"^\w+:", val) and os.path.exists(val) and not os.path.isabs(val):
            val = str(Path(val).resolve())
        out.append(f"{key}={_quote(val) if key in ('score.model', 'score.out_dir') else val}")
    return out


def _ingest_cfg(c: dict[str, Any]):
    from pipeline.io.config import IngestConfig

    node = c.get("ingest")
    return IngestConfig.from_dict(node) if node else IngestConfig.from_yaml()


def run(cfg) -> dict[str, Any]:
    """Score ``cfg.score.inputs`` with ``cfg.score.model``; write everything to ``cfg.score.out_dir``.

    Returns
    -------
    dict
        The summary (counts, ``n_failed``, timings, output paths) when nothing failed.

    Raises
    ------
    SystemExit
        With code 1, after writing all outputs, when some file failed.
    ValueError
        When there is nothing to score or the config is wrong; ``ModelNotFound`` when
        the model is not there (the CLI prints either as one line).
    """
    from pipeline.learn.tracking import configure
    from pipeline.scoring import ScoreConfig, load_locator, score_paths, summary, write_outputs

    c = to_dict(cfg)
    sc = ScoreConfig.from_dict(c.get("score"))
    if not sc.inputs:
        raise ValueError(f"nothing to score: give measurement files (score.inputs=[...])\n{USAGE}")
    tracking = c.get("tracking") or {}
    if tracking.get("uri"):
        configure(tracking["uri"])
    models_dir = (c.get("paths") or {}).get("models")
    locator = load_locator(sc.model, models_dir=models_dir)
    out_dir = resolve(sc.out_dir)
    work = out_dir / "ingested" if sc.keep_ingested else None
    result = score_paths(list(sc.inputs), locator, sc, features_cfg=c.get("features"),
                         ingest_cfg=_ingest_cfg(c), work_dir=work)  # fmt: skip
    paths = write_outputs(result, out_dir, sc)
    s = summary(result)
    s["outputs"] = paths
    failed = result.counts()["error"] + (result.counts()["unscorable"] if sc.fail_on_unscorable else 0)
    s["n_failed"] = failed
    print(f"scored {s['n_files']} file(s) with {locator.source}: ok {s['ok']}, unscorable {s['unscorable']}, "
          f"error {s['error']}, skipped {s['skipped']} ({s['seconds'].get('total', 0):.1f} s + "
          f"{s['seconds'].get('report', 0):.1f} s report)")  # fmt: skip
    bad = result.table[result.table["status"].isin(("error", "unscorable"))]
    for _, row in bad.head(20).iterrows():
        reason = str(row["reason"])
        print(f"  {row['status']}: " + (reason if reason.startswith(str(row["file"])) else f"{row['file']}: {reason}"))
    if len(bad) > 20:
        print(f"  ... and {len(bad) - 20} more (see {paths['csv']})")
    print(f"wrote {paths['csv']}\nwrote {paths.get('md') or paths.get('html')}")
    log.info("score: %s", {k: v for k, v in s.items() if k != "ingests"})
    if failed:
        raise SystemExit(1)
    return s
