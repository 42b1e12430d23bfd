"""Suite-wide collection: how the tests split over pytest-xdist's two workers.

``pyproject.toml`` runs the suite with ``-n 2 --dist loadgroup --no-loadscope-reorder`` (CI's host has two cores).
Each test file is one group, so a module-scoped fixture (the smoke pipeline's DVC repro) is
built once; the scoring tests share a session-scoped trained bundle and measurement batch,
so that directory is one group.  Groups holding a ``slow`` test are handed out first: the
smoke pipeline alone is about half of the suite's test time, and started last it left one
worker idle for most of its run (582 s wall; first, with one thread per worker, 440 s).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

if os.environ.get("PYTEST_XDIST_WORKER"):
    # One thread per worker, passed on to the smoke pipeline's subprocesses too: two workers
    # each running OpenMP (the trees) or BLAS on both cores spin against each other, and the
    # learn tests ran ten times slower beside the smoke pipeline.
    for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_var, "1")

# Directories whose session-scoped fixtures are costly enough to build once.
SHARED_SESSION = ("scoring",)


def _group(item, root: Path) -> str:
    rel = Path(item.path).relative_to(root)
    return rel.parts[0] if rel.parts[0] in SHARED_SESSION else rel.as_posix()


def pytest_configure(config):
    if os.environ.get("PYTEST_XDIST_WORKER"):
        from threadpoolctl import threadpool_limits

        threadpool_limits(1)          # the libraries a plugin loaded before the variables were set


def pytest_collection_modifyitems(config, items):
    root = Path(__file__).parent
    groups = {id(item): _group(item, root) for item in items}
    slow = {groups[id(item)] for item in items if item.get_closest_marker("slow")}
    # xdist schedules groups in collection order; a stable sort keeps each file's own order
    items.sort(key=lambda item: groups[id(item)] not in slow)
    for item in items:
        item.add_marker(pytest.mark.xdist_group(groups[id(item)]))
