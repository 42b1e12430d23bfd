"""Composing the Hydra configuration outside ``@hydra.main`` (tests, notebooks, DVC stages)."""

from __future__ import annotations

import os
from pathlib import Path
import dataclasses
from typing import Any, Mapping, Sequence

from omegaconf import DictConfig, OmegaConf

from pipeline.paths import repo_root


def conf_dir() -> Path:
    return repo_root() / "conf"


def ensure_root_env() -> Path:
    """Point ``paths.root`` at the repository root for this process."""
    root = repo_root()
    os.environ.setdefault("SCREENWATCH_ROOT", str(root))
    return root


def compose(overrides: Sequence[str] = (), config_name: str = "config") -> DictConfig:
    """The composed configuration, as ``screenwatch <verb> *overrides`` would see it."""
    from hydra import compose as hydra_compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    ensure_root_env()
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3"):
        return hydra_compose(config_name=config_name, overrides=list(overrides))


def to_dict(cfg: DictConfig | dict) -> dict[str, Any]:
    """A plain, resolved dict of a config node."""
    if isinstance(cfg, dict):
        return cfg
    return OmegaConf.to_container(cfg, resolve=True)  # type: ignore[return-value]


def flatten(d: dict, prefix: str = "") -> dict[str, Any]:
    """``{"a": {"b": 1}}`` -> ``{"a.b": 1}``, for logging params to MLflow."""
    out: dict[str, Any] = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out


def dataclass_from_mapping(klass: type, data: Mapping[str, Any] | None, where: str) -> Any:
    """Build a (nested) parameter dataclass from a partial mapping; missing keys keep defaults.

    Nested dataclass fields recurse, lists become tuples and scalars take the default's
    type.  An unknown key raises ``ValueError`` naming ``where``: a typo in a config file
    must not pass silently.
    """
    d = dict(data or {})
    fields = {f.name for f in dataclasses.fields(klass)}
    unknown = sorted(set(d) - fields)
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {unknown}; expected some of {sorted(fields)}")
    defaults = klass()
    kwargs: dict[str, Any] = {}
    for name, value in d.items():
        default = getattr(defaults, name)
        if dataclasses.is_dataclass(default):
            kwargs[name] = dataclass_from_mapping(type(default), value, f"{where}.{name}")
        elif value is None or default is None:
            kwargs[name] = value
        elif isinstance(default, tuple) or isinstance(value, list):
            kwargs[name] = tuple(value)
        else:
            kwargs[name] = type(default)(value)
    return klass(**kwargs)
