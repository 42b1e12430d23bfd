"""Where things live.  Every path resolves against the repository root, never the CWD."""

from __future__ import annotations

import os
from pathlib import Path


def repo_root() -> Path:
    """Root of the screenwatch checkout (``SCREENWATCH_ROOT`` overrides it)."""
    env = os.environ.get("SCREENWATCH_ROOT")
    if env:
        return Path(env).resolve()
    here = Path(__file__).resolve().parent
    for candidate in (here.parent, *here.parents):
        if (candidate / "conf" / "config.yaml").exists():
            return candidate
    return Path.cwd().resolve()


def resolve(path: str | os.PathLike) -> Path:
    """An absolute path: relative paths are taken against :func:`repo_root`."""
    p = Path(path)
    return p if p.is_absolute() else repo_root() / p
