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


#: Top-level node of per-option values: ``option_overrides.<group>.<option>`` (conf/config.yaml).
OPTION_OVERRIDES = "option_overrides"
#: The groups a DVC stage swaps (``train@<model>``), and so the only ones the node may name: the
#: train stages declare it as a param, the others do not, and would go stale unseen.
SWAPPED_GROUPS = ("model",)


def apply_option_overrides(cfg: DictConfig) -> DictConfig:
    """Merge ``option_overrides.<group>.<option>`` onto ``cfg[group]`` where ``group`` holds ``option``.

    DVC trains ``train@mlp`` and ``train@hgb`` on the one ``params.yaml`` by swapping its
    ``model`` group (:func:`pipeline.params.load_params`), so ``model.x=y`` only reaches
    ``params.yaml``'s own model.  A value meant for one option goes here instead, e.g.
    ``option_overrides: {model: {hgb: {estimator: {max_iter: 150}}}}``; it applies whichever
    way the option was chosen (a swap, ``model=hgb`` on the command line, an experiment).

    Parameters
    ----------
    cfg : DictConfig
        A composed configuration; changed in place and returned.

    Raises
    ------
    ValueError
        A group outside :data:`SWAPPED_GROUPS`, or a key its option does not have (a misspelt
        override would otherwise do nothing).
    """
    table = cfg.get(OPTION_OVERRIDES)
    if not table:
        return cfg
    for group, by_option in table.items():
        if group not in SWAPPED_GROUPS:
            raise ValueError(f"{OPTION_OVERRIDES}.{group}: only {', '.join(SWAPPED_GROUPS)} can be overridden per "
                             f"option (DVC swaps no other group); set {group}.<key> directly")
        node = cfg.get(group)
        if not isinstance(node, DictConfig) or "name" not in node:
            raise ValueError(f"{OPTION_OVERRIDES}.{group}: the config has no group {group!r} with a 'name'")
        extra = (by_option or {}).get(node.name)
        if extra is None:
            continue
        base = OmegaConf.create(OmegaConf.to_container(node, resolve=False))
        OmegaConf.set_struct(base, True)                  # new keys raise instead of being added
        try:
            merged = OmegaConf.merge(base, extra)
        except Exception as exc:  # omegaconf's ConfigKeyError and friends
            key = getattr(exc, "full_key", None)
            what = f"{group}={node.name} has no key {key!r}" if key else str(exc).splitlines()[0]
            raise ValueError(f"{OPTION_OVERRIDES}.{group}.{node.name}: {what}") from exc
        OmegaConf.set_struct(merged, False)
        cfg[group] = merged
    return cfg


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
