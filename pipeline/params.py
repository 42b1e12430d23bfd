"""``params.yaml``: the composed configuration DVC stages read.

``dvc exp run -S key=value`` composes ``conf/`` with the overrides and dumps the result
to ``params.yaml`` before the stages run; a plain ``dvc repro`` does not compose.  So
``params.yaml`` is committed, written by the same composition DVC uses
(:func:`write_params`), and a test keeps it equal to ``conf/``.  Stages run by DVC read it
(``python -m pipeline.stages STAGE --params params.yaml``); ``screenwatch VERB key=value`` composes
``conf/`` itself.  Either way the stage sees the same values.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path
from typing import Sequence

from omegaconf import DictConfig, OmegaConf

from pipeline.config import conf_dir
from pipeline.paths import repo_root

#: Environment that would bake machine-specific values into params.yaml.
_LOCAL_ENV = ("SCREENWATCH_ROOT", "MLFLOW_TRACKING_URI")


@contextlib.contextmanager
def _portable_env():
    saved = {k: os.environ.pop(k) for k in _LOCAL_ENV if k in os.environ}
    try:
        yield
    finally:
        os.environ.update(saved)


def compose_params(overrides: Sequence[str] = ()) -> str:
    """``params.yaml`` text for ``overrides``, exactly as DVC's Hydra composition writes it."""
    import tempfile

    from dvc.utils.hydra import compose_and_dump

    from hydra.core.global_hydra import GlobalHydra

    conf, root = str(conf_dir()), str(repo_root())       # before the environment is cleared
    with _portable_env(), tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "params.yaml"
        GlobalHydra.instance().clear()
        compose_and_dump(out, conf, None, "config", root, list(overrides))
        return out.read_text()


def write_params(path: str | os.PathLike | None = None, overrides: Sequence[str] = ()) -> Path:
    from pipeline.io.atomic import write_text

    return write_text(path or repo_root() / "params.yaml", compose_params(overrides))


def load_params(path: str | os.PathLike, swaps: Sequence[str] = ()) -> DictConfig:
    """The composed config from ``path``, with whole groups swapped by ``group=option``.

    The option is composed by Hydra (its own ``defaults``, e.g. ``conf/model/corner_state``,
    included), ``option_overrides`` (:func:`pipeline.config.apply_option_overrides`) go on
    top, and interpolations resolve against ``path``'s values.
    """
    from pipeline.config import apply_option_overrides, compose

    cfg = OmegaConf.load(path)
    for s in swaps:
        if "=" not in s:
            raise ValueError(f"expected group=option, got {s!r}")
        group, option = s.split("=", 1)
        node = cfg.get(group)
        if isinstance(node, DictConfig) and node.get("name") == option:
            continue                              # already that option, with its -S overrides
        file = conf_dir() / group / f"{option}.yaml"
        if not file.exists():
            raise ValueError(f"no config {group}={option} (looked for {file})")
        node = compose([f"{group}={option}"])[group]
        cfg[group] = OmegaConf.create(OmegaConf.to_container(node, resolve=False))
    apply_option_overrides(cfg)
    OmegaConf.resolve(cfg)
    return cfg


if __name__ == "__main__":
    import sys

    print(write_params(overrides=sys.argv[1:]))
