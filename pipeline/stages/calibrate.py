"""``screenwatch calibrate``: the twin's per-configuration parameters from Tables 6 and 8.

Reads the ``calibration`` node (``conf/calibration/default.yaml``), fits each configuration
and condition with :func:`pipeline.dynamics.calibration.calibrate`, predicts the check
configurations from the fitted per-type twins, prints the model-vs-measurement tables and
writes (atomically, paths against the repo root):

- ``conf/isolator/calibrated/<fit>_<cond>.yaml``: per-corner dynamic ``kz, kx`` (what the
  linear model uses) plus ``kz_static, kx_static`` (ignored by the linear model);
- ``conf/screen/calibrated/<fit>_<cond>.yaml``: the screen with the fitted CG (folded into
  ``a, b, c``) and inertias, its isolator default pointing at the file above: compose with
  ``screen=calibrated/config2_cold``;
- ``conf/campaign/calibrated_twin.yaml``: per configuration 1-9 and condition, the per-corner
  stiffness, CG shift and inertias (fitted or predicted), for the virtual rig;
- ``reports/calibration/calibration.md`` and ``.json``.
"""

from __future__ import annotations

import json
import logging
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np
import yaml
from omegaconf import OmegaConf

from pipeline.config import conf_dir, to_dict
from pipeline.dynamics.calibration import (CalibrationBounds, CalibrationResult, CalibrationTarget, Lateral,
                                           ModeTarget, Twin, calibrate, evaluate, lateral_roll_frequencies,
                                           predict_with_changes, roll_bounce_ratio_limit)
from pipeline.dynamics.config import screen_from_cfg
from pipeline.io.atomic import write_text
from pipeline.names import CORNERS
from pipeline.paths import resolve

log = logging.getLogger(__name__)
CONDITIONS = ("cold", "hot")


def _preset(name: str) -> dict:
    path = conf_dir() / "isolator" / f"{name}.yaml"
    if not path.exists():
        raise ValueError(f"calibration: no isolator preset {name!r} (looked for {path})")
    return OmegaConf.to_container(OmegaConf.load(path), resolve=True)


def build_target(name: str, node: Mapping[str, Any], c: Mapping[str, Any], six_dof: bool = False) -> CalibrationTarget:
    """A :class:`CalibrationTarget` from a ``fits.<fit>.<cond>`` node (mm, Hz).

    ``six_dof``: the target of the 6-DOF twin: each mode pairs with its ``twin_dof``
    (default: its ``dof``) and every representable mode is fitted (``fit: auto`` is about
    the 4-DOF model's reach); ``twin_note`` replaces the 4-DOF note.
    """
    static = {k: float(v) * 1e-3 for k, v in (node.get("static_mm") or {}).items()}
    modes = []
    for m in node.get("modes") or []:
        fit = m.get("fit", True)
        dof, note = m.get("dof"), str(m.get("note", "") or "")
        if six_dof:
            dof, fit, note = m.get("twin_dof", dof), m.get("twin_fit", True), str(m.get("twin_note", "") or "")
        modes.append(ModeTarget(label=str(m["label"]), freq_hz=float(m["freq_hz"]), dof=dof,
                                damping_ratio=None if m.get("damping_ratio") is None else float(m["damping_ratio"]),
                                fit=True if fit == "auto" else bool(fit), note=note))
    return CalibrationTarget(name=name, static_compression=static, modes=tuple(modes),
                             static_tol=float(c.get("static_tol_mm", 2.0)) * 1e-3,
                             freq_sigma=float(c.get("freq_sigma_rel", 0.01)),
                             freq_tol=float(c.get("freq_tol_rel", 0.05)),
                             damping_sigma=float(c.get("damping_sigma_rel", 0.2)))


def resolve_reach(target: CalibrationTarget, node: Mapping[str, Any], base, bounds, dyn_ratio0) -> CalibrationTarget:
    """Apply ``fit: auto``: leave a roll target out when the 4-DOF model cannot reach it."""
    auto = {str(m["label"]) for m in node.get("modes") or [] if m.get("fit", True) == "auto"}
    by_dof = {m.dof: m for m in target.modes if m.dof}
    if not auto or "z" not in by_dof:
        return target
    limit = roll_bounce_ratio_limit(base, bounds, dyn_ratio0)
    new = []
    for m in target.modes:
        if m.label in auto and m.dof == "roll":
            ratio = m.freq_hz / by_dof["z"].freq_hz
            if ratio > limit * (1 + target.freq_tol):
                why = (f"not fitted: measured roll/bounce {ratio:.2f} > {limit:.2f}, the most the 4-DOF model "
                       f"reaches with Jx at its lower bound (roll is restrained by kz alone; no lateral DOF)")
                m = ModeTarget(m.label, m.freq_hz, m.dof, m.damping_ratio, False, "; ".join(filter(None, [m.note, why])))
        new.append(m)
    return CalibrationTarget(target.name, target.static_compression, tuple(new), target.static_tol,
                             target.freq_sigma, target.freq_tol, target.damping_sigma)


@dataclass
class Check:
    name: str
    config: int
    condition: str
    source: str
    twin: Twin
    residuals: list
    note: str = ""


@dataclass
class Calibration:
    """The 4-DOF fits (training presets), the 6-DOF twin fits (the rig) and the checks of each."""

    results: dict[str, CalibrationResult] = field(default_factory=dict)   # key: <fit>_<cond>
    meta: dict[str, dict] = field(default_factory=dict)                   # key -> config, type, preset, ...
    checks: list[Check] = field(default_factory=list)
    twins: dict[str, CalibrationResult] = field(default_factory=dict)     # key: <fit>_<cond>, 6-DOF
    twin_checks: list[Check] = field(default_factory=list)


def calibrate_all(c: Mapping[str, Any], screen_cfg: Mapping[str, Any]) -> Calibration:
    """Fit every ``fits`` entry and predict every ``checks`` entry of the calibration node ``c``."""
    bounds_all = dict(c.get("bounds") or {})
    out = Calibration()
    for fit_name, fnode in (c.get("fits") or {}).items():
        tname = fnode.get("type")
        tnode = (c.get("types") or {}).get(tname)
        if tnode is None:
            raise ValueError(f"calibration.fits.{fit_name}.type {tname!r} is not in calibration.types")
        preset = _preset(tnode["preset"])
        base = screen_from_cfg({"screen": screen_cfg, "isolator": preset})
        r0 = float(tnode.get("dyn_ratio0", 1.0))
        bounds = CalibrationBounds({**bounds_all, **(tnode.get("bounds") or {})})
        free = list(fnode.get("free", tnode.get("free")))
        for cond in CONDITIONS:
            if cond not in fnode:
                continue
            key = f"{fit_name}_{cond}"
            target = build_target(key, fnode[cond], c)
            target = resolve_reach(target, fnode[cond], base, bounds, r0)
            res = calibrate(base, target, bounds, free, dyn_ratio0=r0)
            out.results[key] = res
            probe_free = free + [n for n in (c.get("probe") or []) if n not in free]
            probe = None
            if len(probe_free) > len(free):
                pr = calibrate(base, target, bounds, probe_free, dyn_ratio0=r0, start=res.values)
                probe = {"free": probe_free, "flags": {n: list(f) for n, f in pr.non_identifiable.items()},
                         "values": pr.values, "goal_met": pr.goal_met}
            out.meta[key] = {"fit": fit_name, "config": int(fnode["config"]), "condition": cond, "type": tname,
                             "preset": tnode["preset"], "free": free, "dyn_ratio0": r0,
                             "roll_bounce_limit": roll_bounce_ratio_limit(base, bounds, r0),
                             "lateral_roll_hz": lateral_roll_frequencies(res.twin.screen), "probe": probe}
            log.info("calibrated %s: success=%s cost=%.3g", key, res.success, res.cost)
            six = c.get("twin")
            if six:
                spec = (six.get("types") or {}).get(tname) or {}
                lateral = Lateral(ky_over_kx=float(spec.get("ky_over_kx", 1.0)), Jz=float(six.get("Jz", 1960.0)))
                tb = CalibrationBounds({**bounds_all, **(tnode.get("bounds") or {}), **(six.get("bounds") or {}),
                                        **(spec.get("bounds") or {})})
                t6 = build_target(key, fnode[cond], c, six_dof=True)
                # `free`: the parameters the 6-DOF fit moves (the rest stay at the 4-DOF solution);
                # default: the 4-DOF fit's plus ky and Jz.
                free6 = list(spec.get("free") or free + ["ky", "Jz"])
                # The 6-DOF cost has several valleys (roll and yaw share ky): fit from each listed
                # start (overrides of the 4-DOF solution) and keep the lowest cost.
                fits6 = [calibrate(base, t6, tb, free6, dyn_ratio0=r0, start={**res.values, **st}, lateral=lateral)
                         for st in (spec.get("starts") or [{}])]
                out.twins[key] = min(fits6, key=lambda f: f.cost)
                out.meta[key]["twin"] = {"free": free6, "ky_over_kx0": lateral.ky_over_kx, "Jz0": lateral.Jz}
                log.info("calibrated 6-DOF twin %s: cost=%.3g goal_met=%s", key, out.twins[key].cost,
                         out.twins[key].goal_met)
    for chk_name, cnode in (c.get("checks") or {}).items():
        for cond in CONDITIONS:
            if cond not in cnode:
                continue
            src = f"{cnode['from']}_{cond}"
            if src not in out.results:
                raise ValueError(f"calibration.checks.{chk_name}.from: no fitted {src!r}")
            for fits, checks in ((out.results, out.checks), (out.twins, out.twin_checks)):
                if src in fits:
                    checks.append(_check(chk_name, cnode, cond, src, fits[src], c))
    return out


def _check(chk_name: str, cnode: Mapping[str, Any], cond: str, src: str, base_res: CalibrationResult,
           c: Mapping[str, Any]) -> Check:
    """Predict a check configuration from a fitted baseline and compare with Tables 6 and 8."""
    twin = predict_with_changes(base_res.twin, cnode.get("changes") or {})
    node = cnode[cond]
    modes = []
    pct = node.get("freq_change_pct") or {}
    for m in base_res.target.modes:
        if m.label in pct:
            modes.append(ModeTarget(m.label, m.freq_hz * (1 + float(pct[m.label]) / 100), m.dof,
                                    None, m.fit, m.note))
    tgt = build_target(f"{chk_name}_{cond}", {"static_mm": node.get("static_mm")}, c)
    tgt = CalibrationTarget(tgt.name, tgt.static_compression, tuple(modes), tgt.static_tol,
                            tgt.freq_sigma, tgt.freq_tol, tgt.damping_sigma)
    note = str(cnode.get("note", "") or "")
    if node.get("alt_static_mm"):
        alt = build_target(tgt.name, {"static_mm": node["alt_static_mm"]}, c)
        gaps = {r.label: r.gap for r in evaluate(twin, alt) if r.kind == "static"}
        note += ("; " if note else "") + "read as " + ", ".join(
            f"{k} {float(v):.0f} mm the gap is {gaps[k]:+.1f} mm" for k, v in node["alt_static_mm"].items())
    return Check(chk_name, int(cnode["config"]), cond, src, twin, evaluate(twin, tgt), note)


# --- tables -------------------------------------------------------------------------

def _fmt(v, spec=".2f", none="—"):
    return none if v is None else format(v, spec)


def _freq_rows(key, config, cond, residuals, source):
    rows = []
    for r in residuals:
        if r.kind != "freq":
            continue
        paired = r.paired_dof or "none (not representable)"
        if r.model is None:
            status = "n/a"
        elif source != "fit":
            status = "predicted"
        else:
            status = "fitted" if r.fitted else "not fitted"
        ok = "" if r.within is None else ("yes" if r.within else "**no**")
        rows.append(f"| {config} | {cond} | {source} | {r.label} | {paired} | {r.measured:.2f} | {_fmt(r.model)} "
                    f"| {_fmt(r.gap, '+.1f')}{'' if r.gap is None else ' %'} | {status} | {ok} |")
    return rows


def _static_row(config, cond, source, residuals):
    st = {r.label: r for r in residuals if r.kind == "static"}
    if not st:
        return None
    cells = [f"{st[c].measured:.0f} / {st[c].model:.1f} ({st[c].gap:+.1f})" if c in st else "—" for c in CORNERS]
    worst = max(abs(r.gap) for r in st.values())
    ok = all(r.within for r in st.values())
    return f"| {config} | {cond} | {source} | " + " | ".join(cells) + f" | {worst:.1f} | {'yes' if ok else '**no**'} |"


def _pair_tables(title: str, intro: str, results: Mapping[str, CalibrationResult], checks: list[Check],
                 meta: Mapping[str, dict]) -> list[str]:
    lines = [f"### {title} vs Table 8 (RBM frequencies, ICP Z responses)", "", intro, "",
             "| Config | Cond | Source | Mode | Model mode | Table 8 [Hz] | Model [Hz] | Gap | Use | Within 5 % |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for key, res in results.items():
        m = meta[key]
        lines += _freq_rows(key, m["config"], m["condition"], res.residuals, "fit")
    for chk in checks:
        lines += _freq_rows(chk.name, chk.config, chk.condition, chk.residuals, f"check ({chk.source})")
    lines += ["", f"### {title} vs Table 6 (static compressions, mm: measured / model (gap))", "",
              "A rigid body puts the four compressions on a plane; Table 6's twist (F1R+F2L-F1L-F2R, 3-13 mm in "
              "every configuration) cannot be fitted and leaves |twist|/4 at each corner.", "",
              "| Config | Cond | Source | F1R | F1L | F2R | F2L | max |gap| | within 2 mm |",
              "|---|---|---|---|---|---|---|---|---|"]
    for key, res in results.items():
        m = meta[key]
        row = _static_row(m["config"], m["condition"], "fit", res.residuals)
        if row:
            lines.append(row)
    for chk in checks:
        row = _static_row(chk.config, chk.condition, f"check ({chk.source})", chk.residuals)
        if row:
            lines.append(row)
    return lines


def tables(cal: Calibration) -> str:
    """The Markdown tables of the report: the 4-DOF training model and the rig's 6-DOF twin
    vs Tables 8 and 6."""
    pairing = ("Pairing by mode shape: each measured RBM is compared with the model mode holding the largest "
               "kinetic-energy share in the paired DOF (`lateral`: y plus yaw). Checks are predictions from the "
               "fitted baseline with the isolator change, against Table 8's measured change.")
    lines = _pair_tables("4-DOF model (training presets)", pairing + " The 4-DOF model has no lateral DOF: its roll is "
                         "held by kz alone and the Resatec's RBM 3 is not representable.",
                         cal.results, cal.checks, cal.meta)
    if cal.twins:
        lines += [""] + _pair_tables("6-DOF twin (the virtual rig)", pairing + " Section 4.2 reads the Resatec's RBM 2 "
                                     "as rolling with some pitching; in the twin, whose Resatecs are stiff laterally, "
                                     "roll sways with y at ~3.3 Hz and the mode near 9 Hz is pitch (see the notes).",
                                     cal.twins, cal.twin_checks, cal.meta)
    return "\n".join(lines)


def parameter_table(cal: Calibration) -> str:
    lines = ["### Fitted parameters", "",
             "| Fit | kz_static F1R/F1L/F2R/F2L [N/mm] | dyn_ratio | kz dyn [N/mm] | kx dyn [N/mm] | CG shift along/up [mm] "
             "| Jy [kg m²] | Jx [kg m²] | ky [N/mm] | Jz [kg m²] | flags |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for key, res in [*cal.results.items(), *((f"{k} (6-DOF)", r) for k, r in cal.twins.items())]:
        tw = res.twin
        iso = tw.screen.isolators
        flags = "; ".join(f"{n}: {', '.join(f.split(':')[0] for f in fl)}" for n, fl in res.non_identifiable.items())
        lines.append(f"| {key} | {'/'.join(f'{v / 1e3:.0f}' for v in tw.kz_static)} | {tw.dyn_ratio:.2f} "
                     f"| {'/'.join(f'{v / 1e3:.0f}' for v in iso.kz)} | {'/'.join(f'{v / 1e3:.0f}' for v in iso.kx)} "
                     f"| {1e3 * tw.cg_shift[0]:+.0f} / {1e3 * tw.cg_shift[1]:+.0f} | {tw.screen.Jy:.0f} "
                     f"| {tw.screen.Jx:.0f} | {'—' if tw.ky is None else '/'.join(f'{v / 1e3:.0f}' for v in tw.ky)} "
                     f"| {'—' if tw.Jz is None else f'{tw.Jz:.0f}'} | {flags or '—'} |")
    lines += ["", "Standard errors (1 sigma, tolerances as sigmas):", ""]
    for key, res in [*cal.results.items(), *((f"{k} (6-DOF)", r) for k, r in cal.twins.items())]:
        parts = []
        for n, p in res.parameters.items():
            se = "inf" if not np.isfinite(p.std_err) else f"{p.std_err:.3g}"
            parts.append(f"{n} = {p.value:.4g} ± {se}")
        lines.append(f"- {key}: " + ", ".join(parts))
    return "\n".join(lines)


def _fit_notes(res: CalibrationResult, indent: str) -> list[str]:
    lines = [f"{indent}- {r.label}: {r.note}" for r in res.residuals if r.kind == "freq" and r.note]
    return lines + [f"{indent}- {n}: " + "; ".join(fl) for n, fl in res.non_identifiable.items()]


def notes(cal: Calibration) -> str:
    lines = ["### Notes", ""]
    for key, res in cal.results.items():
        m = cal.meta[key]
        lo, hi = m["lateral_roll_hz"]
        lines.append(f"- {key}: roll/bounce reach of the 4-DOF model {m['roll_bounce_limit']:.2f}; with a lateral DOF "
                     f"(ky = kx) the fitted twin's (y, roll) modes would be {lo:.2f} / {hi:.2f} Hz.")
        lines += _fit_notes(res, "  ")
        six = cal.twins.get(key)
        if six is not None:
            modes = ", ".join(f"{md.dof} {md.freq_hz:.2f}" for md in six.twin.modes())
            lines.append(f"  - 6-DOF twin (free: {', '.join(m['twin']['free'])}): goal met: {six.goal_met}; "
                         f"modes {modes} Hz")
            lines += _fit_notes(six, "    ")
        if m.get("probe"):
            pf = m["probe"]["flags"]
            lines.append(f"  - probe (free: {', '.join(m['probe']['free'])}): "
                         + ("; ".join(f"{n}: {', '.join(f.split(':')[0] for f in fl)}" for n, fl in pf.items())
                            or "all identified"))
    for chk in cal.checks:
        if chk.note:
            lines.append(f"- config {chk.config} ({chk.condition}): {chk.note}")
    return "\n".join(lines)


def report_markdown(cal: Calibration) -> str:
    return "\n\n".join(["# Calibration of the test-screen twin (Tables 6 and 8)", tables(cal),
                        parameter_table(cal), notes(cal)]) + "\n"


# --- outputs ------------------------------------------------------------------------

def _corner_node(tw: Twin, i: int, lateral: bool = False) -> dict:
    iso = tw.screen.isolators
    node = {"kind": iso.kind[i], "kz": float(round(iso.kz[i], 1)), "kx": float(round(iso.kx[i], 1)),
            "cz": float(round(iso.cz[i], 2)), "cx": float(round(iso.cx[i], 2)),
            "kz_static": float(round(tw.kz_static[i], 1)), "kx_static": float(round(tw.kx_static[i], 1))}
    if lateral:
        node.update(ky=float(round(tw.ky[i], 1)), cy=float(round(tw.cy[i], 2)))
    return node


def isolator_node(name: str, tw: Twin) -> dict:
    """The isolator preset of a fit; a 6-DOF fit's carries the lateral shear ``ky, cy`` too."""
    iso = tw.screen.isolators
    node = {"name": name, "kind": iso.kind[0], "n_per_corner": 1,
            "kz": float(round(iso.kz.mean(), 1)), "kx": float(round(iso.kx.mean(), 1)),
            "cz": float(round(iso.cz.mean(), 2)), "cx": float(round(iso.cx.mean(), 2))}
    if tw.six_dof:
        node.update(ky=float(round(tw.ky.mean(), 1)), cy=float(round(tw.cy.mean(), 2)))
    node.update({"kz_static": float(round(tw.kz_static.mean(), 1)), "kx_static": float(round(tw.kx_static.mean(), 1)),
                 "dyn_ratio": float(round(tw.dyn_ratio, 4)),
                 "corners": {c: _corner_node(tw, i, tw.six_dof) for i, c in enumerate(CORNERS)}})
    return node


def screen_node(name: str, tw: Twin, screen_cfg: Mapping[str, Any], iso_option: str) -> dict:
    s = tw.screen
    return {"defaults": [{"/isolator@_global_.isolator": iso_option},
                         {"/exciter@_global_.exciter": "side_motors"},
                         {"/envelope@_global_.envelope": "test_screen"}],
            "name": name, "mass": float(s.mass), "Jy": float(round(s.Jy, 4)), "Jx": float(round(s.Jx, 4)),
            **({"Jz": float(round(tw.Jz, 4))} if tw.six_dof else {}),
            "a": float(round(s.a, 5)), "b": float(round(s.b, 5)), "c": float(round(s.c, 5)), "w": float(s.w),
            "beta_deg": float(s.beta_deg), "zeta": float(s.zeta), "g": float(s.g),
            "cg_shift_applied": [float(round(v, 5)) for v in tw.cg_shift]}


def _dump(node: dict, header: str) -> str:
    return header + yaml.safe_dump(node, sort_keys=False, default_flow_style=None, width=110)


def twin_entry(tw: Twin, source: str, fitted: bool) -> dict:
    """One configuration and condition of the rig's table: the 6-DOF twin when fitted so
    (``ky``, ``Jz``), and per corner the static operating point the rig's laws are shaped to."""
    s = tw.screen
    d = tw.static_compression()
    corners = {}
    for i, c in enumerate(CORNERS):
        node = _corner_node(tw, i)
        if tw.ky is not None:
            node.update(ky=float(round(tw.ky[i], 1)), cy=float(round(tw.cy[i], 2)))
        node.update(static_mm=float(round(1e3 * d[c], 3)), load_n=float(round(tw.kz_static[i] * d[c], 2)))
        corners[c] = node
    out = {"source": source, "fitted": fitted, "six_dof": tw.six_dof, "dyn_ratio": float(round(tw.dyn_ratio, 4)),
           "mass": float(s.mass), "Jy": float(round(s.Jy, 4)), "Jx": float(round(s.Jx, 4)),
           "Jz": None if tw.Jz is None else float(round(tw.Jz, 4)),
           "a": float(round(s.a, 5)), "b": float(round(s.b, 5)), "c": float(round(s.c, 5)), "w": float(s.w),
           "cg_shift": [float(round(v, 5)) for v in tw.cg_shift], "corners": corners}
    return out


def write_outputs(cal: Calibration, c: Mapping[str, Any], screen_cfg: Mapping[str, Any]) -> dict[str, str]:
    o = c.get("outputs") or {}
    sdir = resolve(o.get("screen_dir", "conf/screen/calibrated"))
    idir = resolve(o.get("isolator_dir", "conf/isolator/calibrated"))
    rdir = resolve(o.get("report_dir", "reports/calibration"))
    written: dict[str, str] = {}
    header = "# Generated by `screenwatch calibrate` (pipeline/stages/calibrate.py) from conf/calibration; do not edit.\n"
    # 4-DOF fits under calibrated/, the 6-DOF fits (lateral shear ky and yaw inertia Jz, for sim.dofs=6) under
    # calibrated6/: the same file names, so a scenario's presets switch model form by directory alone.
    sdir6 = resolve(o.get("screen6_dir", "conf/screen/calibrated6"))
    idir6 = resolve(o.get("isolator6_dir", "conf/isolator/calibrated6"))
    for results, sd, idr, suffix, model in ((cal.results, sdir, idir, "", ""),
                                             (cal.twins, sdir6, idir6, "6", "linear 6-DOF model, sim.dofs=6")):
        group = idr.relative_to(conf_dir() / "isolator").as_posix()
        for key, res in results.items():
            m = cal.meta[key]
            iso_name = f"calibrated{suffix}_{key}"
            written[f"isolator{suffix}/{key}"] = str(write_text(idr / f"{key}.yaml", _dump(
                isolator_node(iso_name, res.twin),
                header + f"# Config {m['config']} ({m['type']}, {m['condition']}), from preset {m['preset']}. kz, kx"
                f"{', ky' if suffix else ''}: dynamic ({model or 'linear model'}); kz_static, kx_static: static secant (gravity "
                "compression), ignored by the linear model.\n")))
            written[f"screen{suffix}/{key}"] = str(write_text(sd / f"{key}.yaml", _dump(
                screen_node(f"test_screen{suffix}_{key}", res.twin, screen_cfg, f"{group}/{key}"),
                header + f"# Test screen calibrated to config {m['config']} {m['condition']}{f' ({model})' if model else ''}: compose with "
                f"`screen={sd.relative_to(conf_dir() / 'screen').as_posix()}/{key}`. The CG shift is folded into a, "
                "b, c (cg_shift_applied is for information only).\n")))
    table: dict[str, Any] = {"units": "N/m, N s/m, m, kg, kg m^2; cg_shift = (along towards F2, up) relative to "
                                      "the base screen, already folded into a, b, c",
                             "base_screen": screen_cfg.get("name", "test_screen"), "configs": {}}
    # The rig's table: the 6-DOF twin fits where there are any, else the 4-DOF ones.
    fits, checks = (cal.twins, cal.twin_checks) if cal.twins else (cal.results, cal.checks)
    for key, res in fits.items():
        m = cal.meta[key]
        entry = twin_entry(res.twin, f"fit {key}" + (" (6-DOF)" if res.twin.six_dof else ""), True)
        entry["screen_option"] = f"{sdir.relative_to(conf_dir() / 'screen').as_posix()}/{key}"
        table["configs"].setdefault(int(m["config"]), {})[m["condition"]] = entry
    for chk in checks:
        table["configs"].setdefault(int(chk.config), {})[chk.condition] = twin_entry(
            chk.twin, f"predicted from fit {chk.source} with the isolator change of check {chk.name}", False)
    table["configs"] = dict(sorted(table["configs"].items()))
    written["twin_table"] = str(write_text(resolve(o.get("twin_table", "conf/campaign/calibrated_twin.yaml")), _dump(
        table, header + "# The twin's per-configuration parameters for the virtual rig: configs 1-9 x cold/hot.\n")))
    md = report_markdown(cal)
    written["report_md"] = str(write_text(rdir / "calibration.md", md))
    written["report_json"] = str(write_text(rdir / "calibration.json", json.dumps(report_json(cal), indent=2)))
    return written


def report_json(cal: Calibration) -> dict:
    return {"fits": {k: {**cal.meta[k], **r.as_dict()} for k, r in cal.results.items()},
            "checks": [{"name": ch.name, "config": ch.config, "condition": ch.condition, "source": ch.source,
                        "note": ch.note, "residuals": [r.as_dict() for r in ch.residuals]} for ch in cal.checks]}


def run(cfg) -> Calibration:
    c = to_dict(cfg)
    if "calibration" not in c or c["calibration"] is None:
        raise ValueError("config has no calibration node: add +calibration=default")
    calib = c["calibration"]
    cal = calibrate_all(calib, c["screen"])
    print(report_markdown(cal))
    if calib.get("write", True):
        written = write_outputs(cal, calib, c["screen"])
        for k, v in written.items():
            log.info("wrote %s: %s", k, v)
        print("wrote:\n" + "\n".join(f"  {v}" for v in written.values()))
    return cal
