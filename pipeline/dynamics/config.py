"""Build model objects from the Hydra config (``screen``, ``isolator``, ``exciter``, ``envelope``).

The configs speak the thesis's units (kg·cm for working moments); everything built here is SI.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from pipeline.dynamics.envelope import Envelope
from pipeline.dynamics.exciters import Drive, Excitation, GearboxExciter, SideMotors, TopMotors
from pipeline.dynamics.params import Isolators, ScreenParams
from pipeline.names import CORNERS

KGCM_TO_KGM = 0.01


def _get(cfg: Mapping[str, Any], key: str, where: str):
    if key not in cfg or cfg[key] is None:
        raise ValueError(f"config {where + '.' if where else ''}{key} is missing")
    return cfg[key]


def isolators_from_cfg(iso: Mapping[str, Any]) -> Isolators:
    """Per-corner stiffness/damping from an ``isolator`` node, with its per-corner overrides."""
    n = float(iso.get("n_per_corner", 1) or 1)
    if n <= 0:
        raise ValueError(f"config isolator.n_per_corner must be positive, got {n}")
    base = {k: float(_get(iso, k, "isolator")) for k in ("kz", "kx", "cz", "cx")}
    # lateral shear: only the 6-DOF model uses it; an isotropic pad unless the preset says
    base["ky"] = float(iso.get("ky") or base["kx"])
    base["cy"] = float(iso.get("cy") or base["cx"])
    overrides = iso.get("corners") or {}
    unknown = set(overrides) - set(CORNERS)
    if unknown:
        raise ValueError(f"config isolator.corners names unknown corner(s) {sorted(unknown)}; expected {CORNERS}")
    vals: dict[str, list[float]] = {k: [] for k in ("kz", "kx", "ky", "cz", "cx", "cy")}
    kinds = []
    ratio = []
    for corner in CORNERS:
        o = overrides.get(corner) or {}
        for k in vals:
            v = float(o.get(k, base[k]))
            vals[k].append(v * n if k in ("kz", "kx", "ky") else v)
        kinds.append(str(o.get("kind", iso.get("kind", "unknown"))))
        # a calibrated preset's static secant (`screenwatch calibrate`); the linear model ignores it
        ks = o.get("kz_static") if "kz" in o else o.get("kz_static", iso.get("kz_static"))
        ratio.append(float(o.get("kz", base["kz"])) / float(ks) if ks else float(iso.get("dyn_ratio") or np.nan))
    return Isolators(kz=np.array(vals["kz"]), kx=np.array(vals["kx"]), cz=np.array(vals["cz"]),
                     cx=np.array(vals["cx"]), kind=tuple(kinds), name=str(iso.get("name", "custom")),
                     ky=np.array(vals["ky"]), cy=np.array(vals["cy"]), dyn_ratio=np.array(ratio))


def screen_from_cfg(cfg: Mapping[str, Any]) -> ScreenParams:
    """ScreenParams from a composed config holding ``screen`` and ``isolator``."""
    s = _get(cfg, "screen", "")
    p = ScreenParams(
        mass=float(_get(s, "mass", "screen")), Jy=float(_get(s, "Jy", "screen")), Jx=float(_get(s, "Jx", "screen")),
        a=float(_get(s, "a", "screen")), b=float(_get(s, "b", "screen")), c=float(_get(s, "c", "screen")),
        w=float(_get(s, "w", "screen")), beta_deg=float(s.get("beta_deg", 0.0)), zeta=float(s.get("zeta", 1.0)),
        g=float(s.get("g", 9.81)), isolators=isolators_from_cfg(_get(cfg, "isolator", "")),
        name=str(s.get("name", "custom")), Jz=None if s.get("Jz") is None else float(s["Jz"]))
    return p.validate()


def envelope_from_cfg(env: Mapping[str, Any]) -> Envelope:
    keys = ("rpm_op", "t_stat", "t_up", "t_down", "duration")
    e = Envelope(**{k: float(_get(env, k, "envelope")) for k in keys},
                 coastdown=str(env.get("coastdown", "linear")), rpm_end=float(env.get("rpm_end", 30.0)))
    return e.validate()


def exciter_from_cfg(ex: Mapping[str, Any]):
    kind = _get(ex, "kind", "exciter")
    wm = float(_get(ex, "working_moment_kgcm", "exciter")) * KGCM_TO_KGM
    common = dict(working_moment=wm, weight_setting=float(ex.get("weight_setting", 1.0)),
                  alpha_deg=float(_get(ex, "alpha_deg", "exciter")), offset_deg=float(ex.get("offset_deg", 0.0)))
    if kind == "gearbox":
        g = tuple(float(v) for v in ex.get("g", [0.0]))
        phase = tuple(float(v) for v in ex.get("gearbox_phase_deg", [0.0] * len(g)))
        return GearboxExciter(e=float(ex["e"]), f=float(ex["f"]), g=g, phase_deg=phase, **common).validate()
    if kind == "side_motors":
        return SideMotors(e=float(ex["e"]), f=float(ex["f"]), g=tuple(float(v) for v in ex.get("g", [0, 0])),
                          **common).validate()
    if kind == "top_motors":
        return TopMotors(e=tuple(float(v) for v in ex["e"]), f=tuple(float(v) for v in ex["f"]), **common).validate()
    raise ValueError(f"config exciter.kind must be gearbox, side_motors or top_motors, got {kind!r}")


def excitation_from_cfg(cfg: Mapping[str, Any]) -> Excitation:
    """The exciter of ``cfg.exciter`` driven through ``cfg.envelope``."""
    exciter = exciter_from_cfg(_get(cfg, "exciter", ""))
    env = envelope_from_cfg(_get(cfg, "envelope", ""))
    ex = cfg["exciter"]
    n = exciter.n_drives
    mism = list(ex.get("speed_mismatch", [0.0] * n))
    phase = list(ex.get("phase_deg", [0.0] * n))
    if len(mism) != n or len(phase) != n:
        raise ValueError(f"config exciter.speed_mismatch / phase_deg need {n} value(s) for {exciter.kind}")
    drives = tuple(Drive(speed_factor=1.0 + float(m), phase_deg=float(p)) for m, p in zip(mism, phase))
    return Excitation(exciter=exciter, envelope=env, drives=drives).validate()
