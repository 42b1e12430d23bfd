"""Refuse a bad scenario config before any run starts, naming the key."""

from __future__ import annotations

from typing import Any, Mapping

from pipeline.names import CORNERS, FAULT_CLASSES, ISOLATOR_KINDS, RESATEC_LAWS, SENSOR_FAMILIES


def _range(node: Mapping[str, Any], key: str) -> tuple[float, float]:
    r = node
    for part in key.split("."):
        if not isinstance(r, Mapping) or part not in r:
            raise ValueError(f"scenarios.{key} is missing")
        r = r[part]
    if not isinstance(r, Mapping) or "min" not in r or "max" not in r:
        raise ValueError(f"scenarios.{key} must be a range {{min: ..., max: ...}}, got {r!r}")
    lo, hi = float(r["min"]), float(r["max"])
    if lo > hi:
        raise ValueError(f"scenarios.{key}: min {lo} > max {hi}")
    return lo, hi


def validate_scenarios(sc: Mapping[str, Any], presets_available: set[str] | None = None) -> None:
    """Check a ``scenarios`` node; raise ValueError naming the offending key."""
    classes = list(sc["fault"]["classes"])
    bad = [c for c in classes if c not in FAULT_CLASSES]
    if bad:
        raise ValueError(f"scenarios.fault.classes: unknown fault corner(s) {bad}; expected {list(FAULT_CLASSES)}")
    lo, hi = _range(sc, "fault.size")
    if lo < 0 or hi >= 1:
        raise ValueError(f"scenarios.fault.size must lie in [0, 1), got [{lo}, {hi}]")
    if not 0 <= float(sc["fault"]["p_soft"]) <= 1:
        raise ValueError("scenarios.fault.p_soft must lie in [0, 1]")
    lo, _ = _range(sc, "nuisance.mass.change")
    if lo <= -1.0:
        raise ValueError(f"scenarios.nuisance.mass.change.min = {lo} would remove all the mass (must be > -1, i.e. -100 %)")
    for key in ("nuisance.mass.cg_shift_x", "nuisance.mass.cg_shift_z", "nuisance.isolator_temperature.celsius",
                "nuisance.motor_temperature.celsius", "nuisance.speed.factor", "nuisance.weight_setting.value",
                "nuisance.motor_phase.deg", "nuisance.motor_speed_mismatch.value", "nuisance.noise.level"):
        _range(sc, key)
    desync = sc["nuisance"].get("motor_desync") or {}
    if desync.get("enabled", False):
        _range(sc, "nuisance.motor_desync.deg")
        if not float(desync.get("rpm", 0)) > 0:
            raise ValueError(f"scenarios.nuisance.motor_desync.rpm must be positive (rpm), got {desync.get('rpm')!r}")
    lo, hi = _range(sc, "nuisance.weight_setting.value")
    if lo <= 0 or hi > 1:
        raise ValueError(f"scenarios.nuisance.weight_setting.value must lie in (0, 1], got [{lo}, {hi}]")
    fams = [f for f in sc["nuisance"]["noise"]["families"] if f not in SENSOR_FAMILIES]
    if fams:
        raise ValueError(f"scenarios.nuisance.noise.families: unknown {fams}; expected {list(SENSOR_FAMILIES)}")
    for name in ("n_runs", "repeats", "chunk_size"):
        if int(sc[name]) < 1:
            raise ValueError(f"scenarios.{name} must be >= 1, got {sc[name]}")
    frac = sc.get("max_failed_fraction", 0.0)
    if not 0.0 <= float(frac) < 1.0:
        raise ValueError(f"scenarios.max_failed_fraction must lie in [0, 1) (a fraction of the runs), got {frac!r}")
    sens = sc["sensitivity"]
    bad = [s for s in sens["sweeps"] if s not in ("all", *CORNERS)]
    if bad:
        raise ValueError(f"scenarios.sensitivity.sweeps: unknown {bad}; expected 'all' or a corner of {CORNERS}")
    for d in sens["dk"]:
        if not -1 < float(d) < 1:
            raise ValueError(f"scenarios.sensitivity.dk value {d} outside (-1, 1)")
    for key, node in (("dofs", sc), ("sensitivity.dofs", sens)):
        if int(node.get("dofs", 4)) not in (4, 6):
            raise ValueError(f"scenarios.{key} must be 4 (the thesis's model) or 6 (lateral bounce and yaw too), "
                             f"got {node.get('dofs')!r}")
    for key, node in (("lift_off", sc), ("sensitivity.lift_off", sens)):
        kinds = node.get("lift_off") or []
        bad = [k for k in kinds if k not in ISOLATOR_KINDS]
        if bad:
            raise ValueError(f"scenarios.{key}: unknown isolator kind(s) {bad}; expected some of {list(ISOLATOR_KINDS)}")
    law = sc.get("resatec_law", "linear")
    if law not in RESATEC_LAWS:
        raise ValueError(f"scenarios.resatec_law must be 'linear' (the 4-DOF model's spring) or 'softplus' "
                         f"(the virtual rig's preloaded mount), got {law!r}")
    if presets_available is not None:
        for key in ("presets", "sensitivity.presets"):
            node = sc if key == "presets" else sc["sensitivity"]
            missing = [p for p in node["presets"] if p not in presets_available]
            if missing:
                raise ValueError(f"scenarios.{key}: no isolator preset {missing} in conf/isolator/")
