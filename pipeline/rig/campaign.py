"""The campaign writer: configs 1-9 of the thesis's test campaign as vendor files + manifest.

Per test (config, condition, repetition), ``<out>/c<N>/``:

- ``<cond>_r<rep>_icp.txt``: catman ASCII, 8 ICP channels (g; the x channels face −x) and
  the two inductive pick-ups ``IGW L``/``IGW R`` (V), 1200 Hz;
- ``<cond>_r<rep>_dysinet.txt``: catman ASCII, the 4 biaxial Dysinets = 8 channels (g);
- ``<cond>_r<rep>_ifm_z.csv`` / ``_ifm_x.csv``: the two VSE002 modules (z sensors + IGW L,
  x sensors + IGW R) at the true 99 974 Hz clock, for the tests selected in ``ifm:``;

per config and condition ``<cond>_hammer_icp.txt`` (force replaces the F1L x ICP) and
``<cond>_hammer_dysinet.txt``; and at ``<out>``: ``manifest.yaml`` (every file, its
metadata and the true labels) and ``campaign_truth.yaml`` (the twin parameters of every
test, the true IFM clock and trigger offsets, the applied Dysinet calibration, where the
ICPs were made to saturate).
"""

from __future__ import annotations

import datetime as _dt
import json
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import yaml

from pipeline.dynamics.config import KGCM_TO_KGM
from pipeline.dynamics.params import ScreenParams
from pipeline.io.atomic import write_text
from pipeline.names import CORNERS, SENSOR_CHANNELS
from pipeline.paths import repo_root
from pipeline.rig import sensors as S
from pipeline.rig.drives import DriveSpec, simulate_drives
from pipeline.rig.isolators import IsolatorLaw, at_operating_point, law_from_cfg
from pipeline.rig.twin import ImpulseForcing, MotorForcing, TwinParams, simulate_twin

CONDITIONS = ("cold", "hot")
ICP_SERIALS = {"F1R_z": 13329, "F1R_x": 11990, "F1L_z": 12250, "F1L_x": 12247,
               "F2R_z": 11991, "F2R_x": 13331, "F2L_z": 17181, "F2L_x": 17179}  # 12247 = F1L x (3.6)
DYSINET_SERIALS = {"F1R": 1231, "F1L": 5561, "F2R": 5562, "F2L": 5563}
ICP_NAMES = {ch: f"ICP {ch.replace('_', ' ')}" for ch in SENSOR_CHANNELS}
DYS_NAMES = {ch: f"Dysinet {ch.replace('_', ' ')}" for ch in SENSOR_CHANNELS}
VSA_NAMES = {ch: f"VSA {ch.replace('_', ' ')}" for ch in SENSOR_CHANNELS}
HAMMER_NAME = "Hammer force"


def channel_maps() -> dict[str, dict]:
    """The manifest's channel maps (vendor name -> canonical channel, unit, sign)."""
    icp = {ICP_NAMES[c]: {"channel": c, "unit": "g", **({"sign": -1} if c.endswith("_x") else {})} for c in SENSOR_CHANNELS}
    icp_op = {**icp, "IGW L": {"channel": "rpm_L", "unit": "V"}, "IGW R": {"channel": "rpm_R", "unit": "V"}}
    icp_h = {k: v for k, v in icp.items() if v["channel"] != "F1L_x"} | {HAMMER_NAME: {"channel": "force", "unit": "N"}}
    dys = {DYS_NAMES[c]: {"channel": c, "unit": "g"} for c in SENSOR_CHANNELS}
    ifm_z = {VSA_NAMES[f"{c}_z"]: {"channel": f"{c}_z", "unit": "g"} for c in CORNERS} | {"IGW L": {"channel": "rpm_L", "unit": "V"}}
    ifm_x = {VSA_NAMES[f"{c}_x"]: {"channel": f"{c}_x", "unit": "g"} for c in CORNERS} | {"IGW R": {"channel": "rpm_R", "unit": "V"}}
    ifm_zh = {k: v for k, v in ifm_z.items() if not k.startswith("IGW")}
    ifm_xh = {k: v for k, v in ifm_x.items() if not k.startswith("IGW")}
    return {"ICP": icp_op, "ICP_HAMMER": icp_h, "DYSINET": dys, "IFM_Z": ifm_z, "IFM_X": ifm_x,
            "IFM_Z_HAMMER": ifm_zh, "IFM_X_HAMMER": ifm_xh}


# ----------------------------------------------------------------------------- test plan


@dataclass
class TestPlan:
    """One test of the campaign and every parameter that produced it."""

    config: int
    condition: str
    repetition: int
    kind: str                      # operational | hammer
    twin: TwinParams
    drive: DriveSpec | None
    temperatures: dict[str, float]
    seed: list[int]
    write_ifm: bool
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def test_id(self) -> str:
        return f"c{self.config}_{self.condition}_{self.kind}_r{self.repetition}"

    def rng(self, purpose: int) -> np.random.Generator:
        return np.random.default_rng(np.random.SeedSequence([*self.seed, purpose]))


def _deep_merge(a: Mapping[str, Any], b: Mapping[str, Any]) -> dict:
    out = dict(a)
    for k, v in (b or {}).items():
        out[k] = _deep_merge(out[k], v) if isinstance(v, Mapping) and isinstance(out.get(k), Mapping) else v
    return out


def _load_preset(name: str) -> dict:
    path = repo_root() / "conf" / "isolator" / f"{name}.yaml"
    if not path.is_file():
        raise ValueError(f"campaign: isolator preset {name!r} not found at {path}")
    return yaml.safe_load(path.read_text()) or {}


def _from_calibration(entry: Mapping[str, Any]) -> dict[str, Any]:
    """A ``screenwatch calibrate`` twin-table entry as ``campaign.configs`` overrides.

    The calibration fits each configuration cold and hot (``{cold: {corners, cg_shift, ...},
    hot: ...}``).  Per corner the cold fit's stiffness, damping, static load and compression
    reach the laws, with the hot fit's as ``<key>_hot`` (see :func:`_calibrated_law`); the
    cold fit's inertias and CG shift reach the rigid body.  An entry already in ``configs``
    shape passes through.
    """
    cold = entry.get("cold") if isinstance(entry, Mapping) else None
    if not isinstance(cold, Mapping) or "corners" not in cold:
        return dict(entry)
    keep = ("kz", "kx", "ky", "cz", "cx", "cy", "load_n", "static_mm")
    out = {"corners": {c: {k: float(v[k]) for k in keep if k in v} for c, v in cold["corners"].items()},
           "cg_shift": [float(x) for x in cold.get("cg_shift", [0.0, 0.0])]}
    out.update({k: float(cold[k]) for k in ("Jx", "Jy", "Jz") if cold.get(k) is not None})
    hot = entry.get("hot")
    if isinstance(hot, Mapping) and "corners" in hot:
        for c, v in hot["corners"].items():
            if c in out["corners"]:
                out["corners"][c].update({f"{k}_hot": float(v[k]) for k in ("kz", "kx", "ky", "load_n", "static_mm")
                                          if k in v})
    return out


def _calibrated_law(law: IsolatorLaw, over: Mapping[str, float], temp: float,
                    temps_fit: tuple[float, float]) -> tuple[IsolatorLaw, bool]:
    """A corner law with a calibration's per-corner values; also whether it follows temperature.

    ``over``: ``kz, kx, ky, cz, cx, cy`` and the static ``load_n`` / ``static_mm`` of the
    cold fit, and the hot fit's as ``<key>_hot``.  With both fits an elastomer's operating
    point (tangent, load, compression) and shear move linearly with its temperature
    between Table 6's cold and hot readings ``temps_fit``, so both fits are reproduced;
    the law is then reshaped to sit at that point (:func:`at_operating_point`).
    """
    law = replace(law, **{k: float(v) for k, v in over.items() if k in ("kz", "kx", "ky", "cz", "cx", "cy")})
    keys = ("kz", "load_n", "static_mm")
    if not all(k in over for k in keys):
        return law, False
    point = [float(over[k]) for k in keys]
    t_cold, t_hot = temps_fit
    follows = law.law != "coil" and all(f"{k}_hot" in over for k in keys) and t_hot - t_cold > 1.0
    if follows:
        f = (temp - t_cold) / (t_hot - t_cold)
        point = [a + f * (float(over[f"{k}_hot"]) - a) for a, k in zip(point, keys)]
        r = point[0] / law.kz
        shear = {k: v + f * (float(over.get(f"{k}_hot", v * r)) - v) for k, v in (("kx", law.kx), ("ky", law.ky))}
        law = replace(law, kz=point[0], **shear)
    return at_operating_point(law, point[1], point[2] * 1e-3), follows


def _law_kind(law: str) -> str:
    return "coil" if law == "coil" else ("rubber" if law == "rubber" else "resatec")


class Campaign:
    """Builds the test plan from a ``campaign`` config node and writes it.

    Parameters
    ----------
    camp : mapping
        The ``campaign`` node (plain dict).
    screen : ScreenParams
        The test screen (geometry and mass; its isolators are replaced per config).
    exciter : mapping
        The ``exciter`` node (geometry of the side motors).
    """

    def __init__(self, camp: Mapping[str, Any], screen: ScreenParams, exciter: Mapping[str, Any]):
        self.c = dict(camp)
        self.screen = screen
        self.exciter = dict(exciter)
        if self.exciter.get("kind", "side_motors") != "side_motors":
            raise ValueError("campaign: the test screen's rig has two side motors (exciter.kind=side_motors)")
        self.types = {name: dict(spec) for name, spec in self.c["isolator_types"].items()}
        self.presets = {name: _load_preset(spec.get("preset", name)) for name, spec in self.types.items()}
        self.base_laws = {name: law_from_cfg(name, spec, self.presets[name]) for name, spec in self.types.items()}
        cfgs = {int(k): dict(v) for k, v in self.c["configs"].items()}
        table = self.c.get("twin_table")
        if table:                                      # calibrated per-config values (same shape as `configs`)
            path = Path(table) if Path(table).is_absolute() else repo_root() / table
            if not path.is_file():
                raise ValueError(f"campaign.twin_table {table!r} does not exist (looked for {path})")
            doc = yaml.safe_load(path.read_text()) or {}
            for k, v in (doc.get("configs", doc) or {}).items():
                cfgs[int(k)] = _deep_merge(cfgs.get(int(k), {}), _from_calibration(v))
        self.configs = cfgs
        for n in self.c["configs_to_write"]:
            if int(n) not in cfgs:
                raise ValueError(f"campaign: config {n} is not in campaign.configs (have {sorted(cfgs)})")
            for corner in CORNERS:
                iso = cfgs[int(n)]["isolators"][corner]
                if iso not in self.base_laws:
                    raise ValueError(f"campaign: config {n} {corner}: isolator {iso!r} not in campaign.isolator_types")
        for cond in self.c["conditions"]:
            if cond not in CONDITIONS:
                raise ValueError(f"campaign: condition {cond!r} unknown; expected {CONDITIONS}")

    # --- truth ------------------------------------------------------------------
    def truth(self, n: int) -> dict[str, Any]:
        """Fault label and per-corner vertical stiffness change vs the healthy preset of the type."""
        cfg = self.configs[n]
        dk = {}
        for corner in CORNERS:
            name = cfg["isolators"][corner]
            kind = _law_kind(self.base_laws[name].law)
            healthy = self.c["healthy"][kind]
            kz = float(self.presets[name]["kz"])
            kz0 = float(_load_preset(self.types.get(healthy, {}).get("preset", healthy))["kz"])
            dk[corner] = round(kz / kz0 - 1.0, 6)
        return {"fault_corner": str(cfg["fault_corner"]), "dk": dk}

    # --- parameters of one test -------------------------------------------------
    def corner_laws(self, n: int, temps: Mapping[str, float], rng: np.random.Generator) -> tuple[IsolatorLaw, ...]:
        cfg = self.configs[n]
        sd = float(self.c["scatter"]["stiffness"])
        laws = []
        for corner in CORNERS:
            name = cfg["isolators"][corner]
            law = self.base_laws[name]
            over = (cfg.get("corners") or {}).get(corner) or {}
            spec = self.types[name]
            alpha, t_ref = float(spec.get("alpha_per_c", 0.0)), float(spec.get("t_ref_c", 11.0))
            if over:
                temps_fit = tuple(float(((cfg.get(k) or {}).get("temperatures") or {}).get(corner, np.nan))
                                  for k in CONDITIONS)
                law, follows = _calibrated_law(law, over, float(temps[corner]), temps_fit)
                if follows:
                    alpha = 0.0               # the fits carry the temperature; no alpha on top
            soften = 1.0 - alpha * (float(temps[corner]) - t_ref)
            laws.append(law.scaled(stiffness=max(soften, 0.3) * (1.0 + sd * rng.standard_normal())))
        return tuple(laws)

    def screen_for(self, n: int) -> ScreenParams:
        cfg = self.configs[n]
        p = replace(self.screen, **{k: float(cfg[k]) for k in ("Jx", "Jy") if cfg.get(k) is not None})
        return p.with_mass_change(float(cfg.get("mass_change", 0.0)), tuple(float(v) for v in cfg.get("cg_shift", [0, 0])))

    def yaw_inertia(self, n: int) -> float:
        return float(self.configs[n].get("Jz") or self.c["twin"]["Jz"])

    def plan(self) -> list[TestPlan]:
        c = self.c
        seed = int(c.get("seed", 0))
        reps = int(c["repetitions"])
        dr = c["drive"]
        sc = c["scatter"]
        ifm = c["ifm"]
        plans = []
        for n in [int(v) for v in c["configs_to_write"]]:
            cfg = self.configs[n]
            kind = _law_kind(self.base_laws[cfg["isolators"]["F1R"]].law)
            for ci, cond in enumerate(c["conditions"]):
                ccfg = cfg[cond]
                for rep in range(1, reps + 1):
                    sd = [seed, n, CONDITIONS.index(cond), rep]
                    rng = np.random.default_rng(np.random.SeedSequence([*sd, 0]))
                    drift = float(sc["temperature_drift_c"][cond]) * (rep - 1)
                    temps = {}
                    for corner in CORNERS:
                        elast = self.base_laws[cfg["isolators"][corner]].law != "coil"
                        temps[corner] = round(float(ccfg["temperatures"][corner]) + (drift if elast else 0.0), 2)
                    laws = self.corner_laws(n, temps, rng)
                    t_down = float(dr["t_down"][kind]) * (float(dr["hot_factor"]) if cond == "hot" else 1.0)
                    t_down *= 1.0 + float(sc["t_down"]) * rng.standard_normal()
                    drive = DriveSpec(
                        rpm_op=float(dr["rpm_op"]) * (1.0 + float(sc["rpm_op"]) * rng.standard_normal()),
                        t_pre=float(dr["t_pre"]), t_up=float(dr["t_up"]), t_steady=float(dr["t_steady"]),
                        t_down=t_down, rpm_end=float(dr["rpm_end"]),
                        tau_mismatch=float(dr["tau_mismatch"]) + float(sc["tau_mismatch"]) * rng.standard_normal(),
                        pendulum_hz=float(dr["pendulum_hz"]) * (1.0 + 0.03 * rng.standard_normal()),
                        coulomb=float(dr["coulomb"]), sync_kappa=float(dr["sync_kappa"]), desync_rpm=float(dr["desync_rpm"]),
                        start_offsets=tuple(rng.uniform(-0.5 * np.pi, 0.5 * np.pi, 2)))
                    tp = TwinParams(self.screen_for(n), laws, Jz=self.yaw_inertia(n))
                    w_ifm = (n in [int(v) for v in ifm["configs"]] and cond in ifm["conditions"]
                             and rep in [int(v) for v in ifm["repetitions"]])
                    plans.append(TestPlan(n, cond, rep, "operational", tp, drive, temps, sd, w_ifm))
                # hammer test, once per config and condition, before the transient tests
                sdh = [seed, n, CONDITIONS.index(cond), 0]
                rng = np.random.default_rng(np.random.SeedSequence([*sdh, 0]))
                temps = {k: float(v) for k, v in ccfg["temperatures"].items()}
                tp = TwinParams(self.screen_for(n), self.corner_laws(n, temps, rng), Jz=self.yaw_inertia(n))
                w_ifm = bool(ifm.get("hammer", False)) and n in [int(v) for v in ifm["configs"]] and cond in ifm["conditions"]
                plans.append(TestPlan(n, cond, 1, "hammer", tp, None, temps, sdh, w_ifm))
        return plans


# ----------------------------------------------------------------------------- simulation


def _speeds_from(hist):
    def f(t):
        ph = np.stack([np.interp(t, hist.t, hist.phase[j]) for j in range(2)])
        w = np.stack([np.interp(t, hist.t, hist.omega[j]) for j in range(2)])
        a = np.stack([np.interp(t, hist.t, hist.alpha[j]) for j in range(2)])
        return ph, w, a
    return f


def _motor_geometry(ex: Mapping[str, Any]) -> tuple[float, np.ndarray, float, float]:
    wm = float(ex["working_moment_kgcm"]) * KGCM_TO_KGM
    g = [float(v) for v in ex.get("g", [0.0, 0.0])]
    pos = np.array([[float(ex["f"]), g[j], float(ex["e"])] for j in range(2)])
    return wm, pos, float(ex.get("alpha_deg", 50.0)), float(ex.get("offset_deg", 0.0))


def simulate_operational(camp: Campaign, plans: list[TestPlan]):
    """Drives and twin response of a batch of operational tests. Returns (drives, result, durations)."""
    c = camp.c
    dr = c["drive"]
    dt_drive = 1.0 / 1200.0
    hist = simulate_drives([p.drive for p in plans], float(dr["max_duration"]), dt_drive)
    durations = [min(h.t_rest + float(dr["t_post"]), float(dr["max_duration"])) for h in hist]
    T = max(durations)
    wm, pos, alpha, off = _motor_geometry(camp.exciter)
    S_ = np.full(len(plans), float(dr["weight_setting"]) * wm / 2.0)
    forcing = MotorForcing([_speeds_from(h) for h in hist], S_, np.broadcast_to(pos, (len(plans), 2, 3)).copy(),
                           alpha_deg=alpha, offset_deg=off, tangential=bool(c["twin"]["tangential"]),
                           lateral=bool(c["twin"]["lateral"]))
    res = simulate_twin([p.twin for p in plans], forcing, T, h=float(c["twin"]["h"]), fs=float(c["twin"]["fs_out"]))
    return hist, res, durations


def blow_times(duration: float, impacts: int, rng: np.random.Generator) -> np.ndarray:
    """A hammer record's blow times, s: ``impacts`` blows spread over 10-85 % of ``duration``,
    each jittered by up to a fifth of half their spacing."""
    base = np.linspace(0.1 * duration, 0.85 * duration, impacts)
    return np.sort(base + rng.uniform(-0.2, 0.2, impacts) * duration / (2 * impacts))


def hammer_forcing(camp: Campaign, plans: list[TestPlan]) -> ImpulseForcing:
    hm = camp.c["hammer"]
    T = float(hm["duration_s"])
    k = int(hm["impacts"])
    times, peaks = [], []
    for p in plans:
        rng = p.rng(7)
        times.append(blow_times(T, k, rng))
        peaks.append(rng.uniform(*[float(v) for v in hm["peak_n"]], k))
    return ImpulseForcing(times, peaks, np.array(hm["point"], float), np.array(hm["direction"], float),
                          contact_s=float(hm["contact_s"]))


# ----------------------------------------------------------------------------- writing


def _header_text(p: TestPlan, extra: Mapping[str, Any] | None = None) -> str:
    laws = p.twin.laws
    d = {"synthetic": True, "generator": "screenwatch virtual rig (pipeline.rig, 6-DOF twin)", "test": p.test_id,
         "isolators": [l.name for l in laws], "law": [l.law for l in laws],
         "kz_N_per_m": [round(l.kz) for l in laws], "kx_N_per_m": [round(l.kx) for l in laws],
         "ky_N_per_m": [round(l.ky) for l in laws], "cz_Ns_per_m": [round(l.cz, 1) for l in laws],
         "temperatures_C": [p.temperatures[c] for c in CORNERS], "mass_kg": p.twin.screen.mass,
         "cg_shift_m": list(p.twin.screen.cg_shift), "Jz": p.twin.Jz}
    if p.drive is not None:
        d.update(rpm_op=round(p.drive.rpm_op, 3), t_down_s=round(p.drive.t_down, 3))
    d.update(extra or {})
    return json.dumps(d, separators=(",", ":")).replace("\t", " ")


def _write_catman(path: Path, cols: Mapping[str, np.ndarray], units: Mapping[str, str], fs: float, header: str,
                  sensors: Mapping[str, str], digits: int, start: _dt.datetime) -> None:
    from pipeline.io.catman import write_catman

    meta = {name: {"sensor": f"Sensor: {sensors.get(name, 'n/a')} SYNTHETIC", "transducer": "SYNTHETIC screenwatch virtual rig"}
            for name in cols}
    first = next(iter(cols))
    meta[first]["linearization"] = "SYNTHETIC twin " + header
    write_catman(path, cols, fs, units, channel_meta=meta, digits=digits, start=start)


def _anomalies(spec):
    from pipeline.io.ifm import APPENDIX_M_ANOMALIES, IfmAnomaly

    if spec in (None, "none", []):
        return ()
    if spec == "appendix_m":
        return APPENDIX_M_ANOMALIES
    return tuple(IfmAnomaly(*[float(v) for v in a]) for a in spec)


def write_test(camp: Campaign, p: TestPlan, out: Path, acc: np.ndarray, fs_twin: float, duration: float,
               hist=None, force: np.ndarray | None = None) -> list[dict]:
    """Sensor/DAQ models and vendor files of one test. Returns its manifest rows (with truth extras)."""
    from pipeline.io.ifm import write_ifm

    c = camp.c
    sc = c["sensors"]
    fs = float(c["fs_hbm"])
    dec = int(round(fs_twin / fs))
    n = int(round(duration * fs)) + 1
    a_hbm = acc[: n * dec : dec][:n]                           # (n, 8) m/s^2 at 1200 Hz
    n = a_hbm.shape[0]
    t = np.arange(n) / fs
    folder = out / f"c{p.config}"
    stem = f"{p.condition}_{'hammer' if p.kind == 'hammer' else f'r{p.repetition}'}"
    cfg = camp.configs[p.config]
    start = _dt.datetime(2022, 5, 30 + 0, 8, 0) + _dt.timedelta(days=p.config // 2, minutes=60 * CONDITIONS.index(p.condition) * 3 + 6 * p.repetition)
    rows = []
    truth_extra: dict[str, Any] = {}
    header = _header_text(p)
    digits = int(c["digits"])

    # ICP ------------------------------------------------------------------------
    ic = sc["icp"]
    shocks = None
    coil = any(l.law == "coil" for l in p.twin.laws)
    if p.kind == "operational" and coil and not cfg.get("wooden_blocks", False):
        rpm = hist.rpm.mean(axis=0)
        rpm_n = np.interp(t, hist.t, rpm)
        sh = sc["shocks"]
        shocks = S.shock_events(rpm_n, fs, p.rng(2), rate_hz=float(sh["rate_hz"]), rpm_band=tuple(sh["rpm_band"]),
                                peak_g=tuple(sh["peak_g"]), ring_hz=float(sh["ring_hz"]), decay_s=float(sh["decay_s"]))
    sign = np.array([-1.0 if ch.endswith("_x") else 1.0 for ch in SENSOR_CHANNELS])
    icp = S.icp(a_hbm, fs, p.rng(1), noise_g=float(ic["noise_g"]), hp_hz=float(ic["hp_hz"]), hp_order=int(ic["hp_order"]),
                range_g=float(ic["range_g"]), shocks=shocks, sign=sign)
    sat = [ch for k, ch in enumerate(SENSOR_CHANNELS) if np.any(np.abs(icp[:, k]) >= float(ic["range_g"]) * 0.999)]
    truth_extra["icp_saturated"] = sat
    cols = {ICP_NAMES[ch]: icp[:, k] for k, ch in enumerate(SENSOR_CHANNELS)}
    units = {name: "g" for name in cols}
    sensors_txt = {ICP_NAMES[ch]: f"PCB ICP S/N {ICP_SERIALS[ch]}" + (" on wooden block" if cfg.get("wooden_blocks") else "")
                   for ch in SENSOR_CHANNELS}
    if p.kind == "hammer":
        name_f1lx = ICP_NAMES["F1L_x"]
        cols = {(HAMMER_NAME if k == name_f1lx else k): (force[:n] if k == name_f1lx else v) for k, v in cols.items()}
        units = {name: ("N" if name == HAMMER_NAME else "g") for name in cols}
        sensors_txt[HAMMER_NAME] = "ICP impact hammer 0.23 mV/N, rubber tip"
        cmap = "ICP_HAMMER"
    else:
        edges = hist.bottom_crossings()
        pk = sc["pickup"]
        cols["IGW L"] = S.pulse_train(t, edges[0], duty=float(pk["duty"]), high_v=float(pk["high_v"]))
        cols["IGW R"] = S.pulse_train(t, edges[1], duty=float(pk["duty"]), high_v=float(pk["high_v"]))
        units["IGW L"] = units["IGW R"] = "V"
        sensors_txt["IGW L"] = sensors_txt["IGW R"] = "IFM IGW200 inductive"
        cmap = "ICP"
    f_icp = folder / f"{stem}_icp.txt"
    _write_catman(f_icp, cols, units, fs, header, sensors_txt, digits, start)
    rows.append({"file": f"c{p.config}/{f_icp.name}", "format": "catman", "sensor_family": "ICP", "fs": fs, "channel_map": cmap})

    # Dysinet ---------------------------------------------------------------------
    dy = sc["dysinet"]
    dys, calib = S.dysinet(a_hbm, fs, p.rng(3), noise_g=float(dy["noise_g"]), offset_g=float(dy["offset_g"]),
                           gain_error=float(dy["gain_error"]), bandwidth_hz=float(dy["bandwidth_hz"]))
    truth_extra["dysinet_calibration"] = {ch: {"offset_g": round(calib["offset_g"][k], 5), "gain": round(calib["gain"][k], 5)}
                                          for k, ch in enumerate(SENSOR_CHANNELS)}
    cols = {DYS_NAMES[ch]: dys[:, k] for k, ch in enumerate(SENSOR_CHANNELS)}
    sens = {DYS_NAMES[ch]: f"Dysinet DA 2202-050 S/N {DYSINET_SERIALS[ch[:3]]} axis {ch[-1]}" for ch in SENSOR_CHANNELS}
    f_dys = folder / f"{stem}_dysinet.txt"
    _write_catman(f_dys, cols, {k: "g" for k in cols}, fs, header, sens, digits, start)
    rows.append({"file": f"c{p.config}/{f_dys.name}", "format": "catman", "sensor_family": "Dysinet", "fs": fs, "channel_map": "DYSINET"})

    # IFM -------------------------------------------------------------------------
    if p.write_ifm:
        im = c["ifm"]
        clock = float(im["true_clock_hz"])
        rng = p.rng(4)
        t0 = float(im["trigger_offset_s"]) + abs(float(im["trigger_jitter_s"]) * rng.standard_normal())
        t0 = round(t0 * clock) / clock                        # on the module's sample grid (no smoothing of the noise)
        dur = min(float(im["duration_s"]), duration - t0 - 0.05)
        anomalies = _anomalies(im.get("anomalies", "appendix_m"))
        slip = sum(a.slip_s for a in anomalies if a.t_s < dur)
        n_hi = int(np.ceil((t0 + dur + slip + 0.01) * clock)) + 2
        n_hi = min(n_hi, int((acc.shape[0] - 3) * clock / fs_twin))
        vs = S.ifm_signal(acc, fs_twin, hp_hz=float(sc["ifm"]["hp_hz"]))
        truth_extra["ifm"] = {"true_clock_hz": clock, "trigger_offset_s": t0, "duration_s": dur,
                              "anomalies": [[a.t_s, a.duration_s, a.warp, a.gain] for a in anomalies]}
        for module, d, pick in (("VSE_Z", "z", 0), ("VSE_X", "x", 1)):
            idx = [k for k, ch in enumerate(SENSOR_CHANNELS) if ch.endswith("_" + d)]
            hi = S.upsample(vs[:, idx], fs_twin, clock, n_hi)
            hi += float(sc["ifm"]["noise_g"]) * rng.standard_normal(hi.shape)
            chans = {VSA_NAMES[SENSOR_CHANNELS[k]]: hi[:, j] for j, k in enumerate(idx)}
            pulses = None
            if p.kind == "operational":
                pulses = {("IGW L" if pick == 0 else "IGW R"): hist.bottom_crossings()[pick]}
            path = folder / f"{stem}_ifm_{d}.csv"
            write_ifm(path, chans, clock, duration_s=dur, pulses=pulses, true_clock_hz=clock, anomalies=anomalies,
                      t_start=t0, module=module, full_scale={k: float(sc["ifm"]["range_g"]) for k in chans},
                      header_extra={"synthetic": "true", "twin": header,
                                    # the module is triggered t0 after the HBM export starts
                                    "start": (start + _dt.timedelta(seconds=t0)).isoformat(timespec="seconds")})
            del hi
            cm = ("IFM_Z" if d == "z" else "IFM_X") + ("_HAMMER" if p.kind == "hammer" else "")
            rows.append({"file": f"c{p.config}/{path.name}", "format": "ifm", "sensor_family": "IFM", "fs": 100000.0,
                         "channel_map": cm, "module": module})

    cond = cfg[p.condition]
    tr = camp.truth(p.config)
    common = {"kind": p.kind, "config": p.config, "condition": p.condition, "repetition": p.repetition,
              "isolators": dict(cfg["isolators"]), "temperatures": dict(p.temperatures),
              "motor_temperatures": {k: float(v) for k, v in cond.get("motor_temperatures", {}).items()},
              "weight_setting": float(c["drive"]["weight_setting"]),
              "static_compression_mm": {k: float(v) for k, v in cond["static_compression_mm"].items()},
              "fault_corner": tr["fault_corner"], "dk": tr["dk"]}
    for r in rows:
        r.update({k: common[k] for k in common})
    return [dict(r, _truth=truth_extra) for r in rows]


def _write_one(args):
    camp, p, out, acc, fs_twin, duration, hist, force = args
    return write_test(camp, p, out, acc, fs_twin, duration, hist, force)


def generate(camp_cfg: Mapping[str, Any], screen: ScreenParams, exciter: Mapping[str, Any], out: Path,
             log=print) -> dict[str, Any]:
    """Simulate and write the campaign under ``out``; returns a summary dict."""
    t_start = time.perf_counter()
    camp = Campaign(camp_cfg, screen, exciter)
    plans = camp.plan()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    c = camp.c
    fs_twin = float(c["twin"]["fs_out"])
    rows: list[dict] = []
    truth_tests: dict[str, Any] = {}
    workers = int(c.get("workers", 1) or 1)
    pool = None
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor
        pool = ProcessPoolExecutor(max_workers=workers)

    def emit(jobs):
        results = pool.map(_write_one, jobs) if pool is not None else map(_write_one, jobs)
        for (_, p, *_rest), rr in zip(jobs, results):
            truth = rr[0].pop("_truth") if rr else {}
            for r in rr:
                r.pop("_truth", None)
            rows.extend(rr)
            truth_tests[p.test_id] = _truth_entry(p, truth, camp)

    ops = sorted((p for p in plans if p.kind == "operational"), key=lambda p: p.twin.laws[0].law)   # one law per batch when split
    bs = int(c["twin"]["batch_size"])
    t_sim = 0.0
    for i in range(0, len(ops), bs):
        batch = ops[i:i + bs]
        t0 = time.perf_counter()
        hist, res, durations = simulate_operational(camp, batch)
        t_sim += time.perf_counter() - t0
        log(f"campaign: simulated {len(batch)} operational tests ({max(durations):.0f} s) in {time.perf_counter() - t0:.0f} s")
        jobs = []
        for b, p in enumerate(batch):
            p.info.update(duration_s=durations[b], t_rest_s=hist[b].t_rest,
                          static_compression_twin_mm={c_: round(1000 * v, 2) for c_, v in zip(CORNERS, res.corner_compression(b)[0])})
            jobs.append((camp, p, out, res.sensor_acc(b), fs_twin, durations[b], hist[b], None))
        emit(jobs)
        del res, jobs
    ham = [p for p in plans if p.kind == "hammer"]
    if ham:
        t0 = time.perf_counter()
        hf = hammer_forcing(camp, ham)
        T = float(c["hammer"]["duration_s"])
        res = simulate_twin([p.twin for p in ham], hf, T, h=float(c["twin"]["h"]), fs=fs_twin)
        t_sim += time.perf_counter() - t0
        fs = float(c["fs_hbm"])
        t_h = np.arange(int(round(T * fs)) + 1) / fs
        jobs = []
        for b, p in enumerate(ham):
            p.info.update(duration_s=T, impacts_s=[round(v, 4) for v in hf.times[b]], peaks_n=[round(v, 1) for v in hf.peaks[b]],
                          static_compression_twin_mm={c_: round(1000 * v, 2) for c_, v in zip(CORNERS, res.corner_compression(b)[0])})
            force = hf.magnitude(b, t_h) + float(c["sensors"]["icp"]["noise_g"]) * 50.0 * p.rng(5).standard_normal(t_h.size)
            jobs.append((camp, p, out, res.sensor_acc(b), fs_twin, T, None, force))
        emit(jobs)
        log(f"campaign: {len(ham)} hammer tests in {time.perf_counter() - t0:.0f} s")
    if pool is not None:
        pool.shutdown()
    manifest = {
        "defaults": {"source": "rig", "screen": screen.name},
        "channel_maps": channel_maps(),
        "files": rows,
    }
    head = ("# screenwatch virtual-rig campaign (SYNTHETIC data, pipeline.rig).  One row per vendor file;\n"
            "# truth: fault_corner and dk (vertical stiffness change vs the healthy preset of the type).\n"
            "# Twin parameters of every test: campaign_truth.yaml beside this file.\n")
    write_text(out / "manifest.yaml", head + yaml.safe_dump(manifest, sort_keys=False, allow_unicode=True, width=200))
    truth = {"synthetic": True, "generator": "pipeline.rig.campaign", "seed": int(c.get("seed", 0)),
             "campaign": {k: c[k] for k in ("name", "configs_to_write", "conditions", "repetitions") if k in c},
             "configs": {int(n): {**camp.truth(int(n)), "description": camp.configs[int(n)].get("description"),
                                  "wooden_blocks": bool(camp.configs[int(n)].get("wooden_blocks", False)),
                                  "cancelled_in_thesis": bool(camp.configs[int(n)].get("cancelled", False))}
                         for n in c["configs_to_write"]},
             "tests": truth_tests}
    write_text(out / "campaign_truth.yaml", yaml.safe_dump(truth, sort_keys=False, allow_unicode=True, width=200))
    size = sum((out / r["file"]).stat().st_size for r in rows)
    return {"out": str(out), "n_files": len(rows), "n_tests": len(plans), "bytes": size,
            "seconds": time.perf_counter() - t_start, "simulate_seconds": t_sim,
            "manifest": str(out / "manifest.yaml")}


def _truth_entry(p: TestPlan, extra: Mapping[str, Any], camp: Campaign) -> dict[str, Any]:
    d = {"config": p.config, "condition": p.condition, "repetition": p.repetition, "kind": p.kind,
         "laws": [l.as_dict() for l in p.twin.laws], "temperatures": p.temperatures,
         "mass_kg": p.twin.screen.mass, "cg_shift_m": list(p.twin.screen.cg_shift), "Jz": p.twin.Jz}
    if p.drive is not None:
        d["drive"] = {k: (list(v) if isinstance(v, tuple) else float(v)) for k, v in p.drive.__dict__.items()}
    d.update(p.info)
    d.update(extra)
    return json.loads(json.dumps(d, default=float))
