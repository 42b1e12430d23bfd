"""``screenwatch VERB [--debug] [-m] key=value ...``: compose the Hydra config and call a stage.

Each verb is one stage module's ``run(cfg)``; the entry point only composes and calls.
Errors print one line and the path of the log unless ``--debug`` is given.
"""

from __future__ import annotations

import importlib
import logging
import os
import sys
import time
import traceback
import uuid
from pathlib import Path
from typing import Mapping

from pipeline.names import REPRO_ENV

VERBS: dict[str, tuple[str, str]] = {
    "pipeline": ("pipeline.params", "the whole DVC pipeline: compose params.yaml from the overrides, then dvc repro"),
    "simulate": ("pipeline.stages.simulate_run", "simulate one run; writes a canonical measurement and a PNG"),
    "modal": ("pipeline.stages.modal", "natural frequencies, damping and mode shapes (format=json for scripts)"),
    "simulate-dataset": ("pipeline.stages.simulate_dataset", "labelled simulated datasets (sensitivity grid, training, hold-out)"),
    "simulate-reference": ("pipeline.stages.simulate_reference", "the commissioning record: one healthy, clean, cool run per scenario"),
    "campaign": ("pipeline.stages.campaign", "virtual test rig: vendor files of configurations 1-9"),
    "calibrate": ("pipeline.stages.calibrate", "fit screen presets to static compressions and RBM frequencies"),
    "ingest": ("pipeline.stages.ingest", "vendor files + manifest -> canonical measurements"),
    "features": ("pipeline.stages.features", "feature tables of the simulated runs and the campaign"),
    "plot-features": ("pipeline.stages.plot_features", "PNG of a test's PSD peaks, half-power widths, orbits, stabilisation diagram"),
    "pair-reference": ("pipeline.stages.pair_reference", "each test beside its commissioning reference (data/paired)"),
    "sensitivity": ("pipeline.stages.sensitivity", "the Section 4.3 sensitivity study and rankings"),
    "train": ("pipeline.stages.train", "train the fault locator (model=svm|mlp|hgb; hgb_ref with paths=paired), log and register it"),
    "evaluate": ("pipeline.stages.evaluate", "score the hold-out and campaign configs 1-9"),
    "score": ("pipeline.stages.score", "score new measurement files with a trained model (--reference: the screen's commissioning tests)"),
}

log = logging.getLogger("screenwatch")


def _usage() -> str:
    lines = ["usage: screenwatch VERB [--debug] [-m] [key=value ...]", "", "verbs:"]
    lines += [f"  {v:<18} {doc}" for v, (_, doc) in VERBS.items()]
    lines += ["", "Overrides are Hydra's: e.g. `screenwatch modal screen=large_screen format=json`."]
    return "\n".join(lines)


def _pipeline_usage() -> str:
    return ("usage: screenwatch pipeline [--debug] [key=value ...]\n\n"
            "Compose params.yaml from conf/ and the overrides (as `dvc exp run -S` would), then `dvc repro`;\n"
            "the trained models of one repro share an MLflow parent run.  E.g. `screenwatch pipeline "
            "scenarios.n_runs=6000`.")


def _score_usage() -> str:
    from pipeline.stages.score import USAGE

    return USAGE


# Verbs whose arguments are not Hydra's, so Hydra cannot answer their -h.
VERB_USAGE = {"pipeline": _pipeline_usage, "score": _score_usage}


def _log_file() -> str:
    try:
        from hydra.core.hydra_config import HydraConfig
        hc = HydraConfig.get()
        return str(Path(hc.runtime.output_dir) / f"{hc.job.name}.log")
    except Exception:  # noqa: BLE001 - no Hydra context: there is no log file to point to
        return "(no log file)"


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help", "help"):
        print(_usage())
        return 0
    verb, rest = argv[0], argv[1:]
    if verb not in VERBS:
        print(f"screenwatch: unknown verb {verb!r}\n\n{_usage()}", file=sys.stderr)
        return 2
    debug = "--debug" in rest
    rest = [a for a in rest if a != "--debug"]
    if verb in VERB_USAGE and any(a in ("-h", "--help") for a in rest[:rest.index("--") if "--" in rest else None]):
        print(VERB_USAGE[verb]())               # the other verbs' -h / --help is Hydra's own
        return 0
    if "--params" in rest:                    # what DVC's stages read (python -m pipeline.stages)
        from pipeline.stages.__main__ import run_from_params

        return run_from_params(VERBS[verb][0], f"screenwatch {verb}", rest, debug)
    if verb == "pipeline":
        return _pipeline(rest, debug)
    if verb == "score":
        from pipeline.stages.score import parse_score_args

        try:
            rest = parse_score_args(rest)
        except ValueError as exc:
            print(f"screenwatch score: {exc}", file=sys.stderr)
            return 2

    import hydra
    from pipeline.config import apply_option_overrides, conf_dir, ensure_root_env

    ensure_root_env()
    module = importlib.import_module(VERBS[verb][0])
    status = {"rc": 0}

    def task(cfg) -> None:
        try:
            module.run(apply_option_overrides(cfg))
        except Exception as exc:  # noqa: BLE001 - the CLI's job is to turn any failure into one line
            if debug:
                raise
            # The traceback goes to the log file only (INFO is below the console handler's level).
            log.info("%s failed:\n%s", verb, traceback.format_exc())
            print(f"screenwatch {verb}: error: {exc}  (log: {_log_file()})", file=sys.stderr)
            status["rc"] = 1

    wrapped = hydra.main(version_base="1.3", config_path=str(conf_dir()), config_name="config")(task)
    saved = sys.argv
    sys.argv = [f"screenwatch-{verb}", *rest, f"hydra.job.name={verb}"]
    try:
        wrapped()
    except SystemExit as exc:  # Hydra exits on bad overrides after printing its own message
        return int(exc.code or 0)
    finally:
        sys.argv = saved
    return status["rc"]


def new_repro_id(environ: Mapping[str, str]) -> tuple[str, str | None]:
    """A new name for one ``screenwatch pipeline`` repro, and the warning to print, if any.

    Every repro gets its own name, so its models share one MLflow parent run and no other
    repro's (:func:`pipeline.learn.tracking.repro_key`). A name already exported in ``environ``
    is not reused: left in a shell, it would merge every later repro into one parent.
    """
    repro = f"pipeline-{time.strftime('%Y%m%dT%H%M%SZ', time.gmtime())}-{uuid.uuid4().hex[:8]}"
    given = environ.get(REPRO_ENV, "").strip()
    warning = (f"ignoring {REPRO_ENV}={given!r} from the environment (it groups bare `dvc repro` "
               "stages; this command names its own repro)") if given else None
    return repro, warning


def _one_line(exc: Exception) -> str:
    """Hydra's composition error on one line: its first line, and the options it lists, if any."""
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    if not lines:
        return type(exc).__name__
    head = lines[0]
    if any(ln.startswith("Available options") for ln in lines):
        i = next(i for i, ln in enumerate(lines) if ln.startswith("Available options"))
        options = [ln for ln in lines[i + 1:] if " " not in ln and ":" not in ln]
        if options:
            head += f" (options: {', '.join(options)})"
    return head


def _pipeline(overrides: list[str], debug: bool = False) -> int:
    """Compose ``params.yaml`` from ``overrides`` (as ``dvc exp run -S`` would), then ``dvc repro``."""
    import shutil
    import subprocess

    from pipeline.params import write_params
    from pipeline.paths import repo_root

    root = repo_root()
    if not (root / ".dvc").is_dir():
        print(f"screenwatch pipeline: {root} is not a DVC project (no .dvc/)", file=sys.stderr)
        return 2
    dvc = shutil.which("dvc")
    if dvc is None:
        print("screenwatch pipeline: no `dvc` on PATH (it comes with `python -m pip install -e .`)", file=sys.stderr)
        return 2
    try:
        path = write_params(root / "params.yaml", overrides)
    except Exception as exc:  # noqa: BLE001 - a bad override is the user's to fix: one line, params.yaml untouched
        if debug:
            raise
        print(f"screenwatch pipeline: cannot compose params.yaml from {' '.join(overrides) or 'conf/'}: "
              f"{_one_line(exc)}", file=sys.stderr)
        return 2
    print(f"composed {path}" + (f" with {' '.join(overrides)}" if overrides else ""), flush=True)
    repro, warning = new_repro_id(os.environ)
    if warning:
        print(f"screenwatch pipeline: {warning}", file=sys.stderr, flush=True)
    print(f"{REPRO_ENV}={repro}", flush=True)       # before dvc's own output, which goes straight to the same stream
    return subprocess.call([dvc, "repro"], cwd=root, env={**os.environ, REPRO_ENV: repro})


if __name__ == "__main__":
    sys.exit(main())
