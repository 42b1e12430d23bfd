"""``python -m pipeline.stages STAGE --params params.yaml [group=option ...] [--debug]``: DVC's way in.

Each ``dvc.yaml`` stage runs this, not ``screenwatch``, so that a stage's code is this file, the
config loader and its own module: an edit to the CLI's help or to ``screenwatch pipeline``
then reruns nothing (``tests/test_dvc_deps.py`` reads each stage's closure from here).
``STAGE`` is a module of this package, dashes for underscores (``simulate-dataset``, ``train``).
``screenwatch VERB --params FILE`` comes here too, so both read ``params.yaml`` the same way.
"""

from __future__ import annotations

import importlib
import logging
import sys
from pathlib import Path


def stages() -> list[str]:
    """The stage names this entry takes: this package's modules, dashes for underscores."""
    return sorted(p.stem.replace("_", "-") for p in Path(__file__).parent.glob("*.py") if not p.stem.startswith("_"))


def stage_module(stage: str) -> str:
    """Module of ``stage`` (``simulate-dataset`` -> ``pipeline.stages.simulate_dataset``).

    Raises
    ------
    ValueError
        Naming the stages there are, when ``stage`` is none of them.
    """
    if stage not in stages():
        raise ValueError(f"unknown stage {stage!r}; the stages are: {', '.join(stages())}")
    return f"{__package__}.{stage.replace('-', '_')}"


def run_from_params(module: str, label: str, argv: list[str], debug: bool = False) -> int:
    """Run ``module.run(cfg)`` on ``cfg`` read from ``argv``'s ``--params FILE``; the exit code.

    ``argv`` is ``[group=option ...] --params FILE [group=option ...]``: the ``group=option``
    arguments swap a whole config group for ``conf/<group>/<option>.yaml`` (``train@mlp`` next to
    ``model=svm`` params), as :func:`pipeline.params.load_params` does.  A failure prints one line
    naming ``label`` (the traceback with ``debug``).
    """
    from pipeline.config import ensure_root_env
    from pipeline.params import load_params

    i = argv.index("--params") if "--params" in argv else -1
    if i < 0 or i + 1 >= len(argv):
        print(f"{label}: --params needs a file", file=sys.stderr)
        return 2
    path, swaps = argv[i + 1], argv[:i] + argv[i + 2:]
    ensure_root_env()
    logging.basicConfig(level=logging.WARNING)
    try:
        cfg = load_params(path, swaps)
        importlib.import_module(module).run(cfg)
    except SystemExit as exc:
        return int(exc.code or 0)
    except Exception as exc:  # noqa: BLE001 - one line for people, the traceback with --debug
        if debug:
            raise
        print(f"{label}: error: {exc}  (rerun with --debug for the traceback)", file=sys.stderr)
        return 1
    return 0


def _usage() -> str:
    return ("usage: python -m pipeline.stages STAGE --params params.yaml [group=option ...] [--debug]\n"
            f"stages: {', '.join(stages())}")


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or {"-h", "--help"} & set(argv):
        print(_usage(), file=sys.stdout if argv else sys.stderr)
        return 0 if argv else 2
    stage, rest = argv[0], argv[1:]
    try:
        module = stage_module(stage)
    except ValueError as exc:
        print(f"pipeline.stages: {exc}", file=sys.stderr)
        return 2
    debug = "--debug" in rest
    return run_from_params(module, f"stage {stage}", [a for a in rest if a != "--debug"], debug)


if __name__ == "__main__":
    sys.exit(main())
