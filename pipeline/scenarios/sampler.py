"""Random training and hold-out scenarios for the classifiers."""

from __future__ import annotations

import copy
from typing import Any, Mapping

import numpy as np

from pipeline.names import CORNERS
from pipeline.scenarios.spec import RunSpec


def _merge(base: Mapping[str, Any], over: Mapping[str, Any]) -> dict:
    out = copy.deepcopy(dict(base))
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, Mapping) and isinstance(out.get(k), Mapping) else v
    return out


def holdout_config(sc: Mapping[str, Any]) -> dict:
    """The ``scenarios`` node with the hold-out's widened nuisance ranges merged in."""
    ho = sc.get("holdout") or {}
    merged = _merge(sc, {"nuisance": ho.get("nuisance", {})})
    merged["n_runs"] = int(ho.get("n_runs", sc["n_runs"]))
    merged["seed"] = int(ho.get("seed", int(sc["seed"]) + 1))
    return merged


def lift_off_kinds(node: Mapping[str, Any]) -> str:
    """``node.lift_off`` (a list of isolator kinds) as the RunSpec's comma-separated string."""
    return ",".join(str(k) for k in (node.get("lift_off") or []))


def sample_runs(sc: Mapping[str, Any], dataset: str = "training") -> list[RunSpec]:
    """Draw ``n_runs`` runs as ``n_runs / repeats`` scenarios of ``repeats`` runs each.

    A scenario fixes the fault and the slow nuisances (mass, CG, temperatures, weight
    setting, healthy scatter); its repeats redraw what changes from one start-stop to the
    next (speed, motor phase, noise level), like the campaign's 5 repetitions.  The
    scenario index is the ``group`` for grouped cross-validation.

    Parameters
    ----------
    sc : mapping
        The ``scenarios`` node (or :func:`holdout_config` of it).
    dataset : str
        Label written into each spec (``training`` or ``holdout``).
    """
    rng = np.random.default_rng(np.random.SeedSequence([int(sc["seed"]), 0 if dataset == "training" else 1]))
    n_runs, repeats = int(sc["n_runs"]), int(sc["repeats"])
    n_scen = -(-n_runs // repeats)
    fault, nz = sc["fault"], sc["nuisance"]
    classes = list(fault["classes"])
    presets = list(sc["presets"])
    families = list(nz["noise"]["families"])
    noise_rms = sc["sensor_noise_rms"]

    def u(node, key: str, default: float) -> float:
        if not node.get("enabled", True):
            return default
        r = node[key]
        return float(rng.uniform(float(r["min"]), float(r["max"])))

    specs: list[RunSpec] = []
    for s in range(n_scen):
        preset = presets[s % len(presets)]
        corner = classes[int(rng.integers(len(classes)))]
        size = float(rng.uniform(fault["size"]["min"], fault["size"]["max"]))
        sign = -1.0 if rng.random() < float(fault["p_soft"]) else 1.0
        dk = np.zeros(4)
        if corner == "all":
            dk[:] = sign * size
        elif corner != "none":
            dk[CORNERS.index(corner)] = sign * size
        scatter = (rng.normal(0.0, float(nz["scatter"]["sigma"]), 4) if nz["scatter"].get("enabled", True)
                   else np.zeros(4))
        slow = dict(
            mass_change=u(nz["mass"], "change", 0.0), cg_shift_x=u(nz["mass"], "cg_shift_x", 0.0),
            cg_shift_z=u(nz["mass"], "cg_shift_z", 0.0),
            iso_temp_c=u(nz["isolator_temperature"], "celsius", float(sc["temperature"]["reference_c"])),
            motor_temp_c=u(nz["motor_temperature"], "celsius", float(sc["temperature"]["reference_c"])),
            weight_setting=u(nz["weight_setting"], "value", 1.0),
        )
        for r in range(repeats):
            if len(specs) == n_runs:
                break
            fam = families[int(rng.integers(len(families)))] if nz["noise"].get("enabled", True) else "model"
            level = u(nz["noise"], "level", 0.0) if nz["noise"].get("enabled", True) else 0.0
            specs.append(RunSpec(
                run_id=f"{dataset}-{len(specs):06d}", dataset=dataset, group=s, repeat=r,
                seed=int(rng.integers(2**31 - 1)), preset=preset, fault_corner=corner,
                dk=tuple(map(float, dk)), dkx=tuple(map(float, float(fault["coupling"]) * dk)),
                scatter=tuple(map(float, scatter)),
                speed_factor=u(nz["speed"], "factor", 1.0), phase_mismatch_deg=u(nz["motor_phase"], "deg", 0.0),
                speed_mismatch=u(nz["motor_speed_mismatch"], "value", 0.0), sensor_family=fam,
                noise_rms=level * float(noise_rms.get(fam, 0.0)), coastdown=str(sc.get("coastdown", "linear")),
                dofs=int(sc.get("dofs", 4)), lift_off=lift_off_kinds(sc),
                **slow))
    return specs
