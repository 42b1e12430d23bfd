"""Small synthetic tests written with the io writers (stand-in for the virtual rig)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from pipeline.io.catman import write_catman
from pipeline.io.ifm import IfmAnomaly, write_ifm
from pipeline.names import CORNERS

G = 9.80665
ICP_MAP = {f"ICP {c} {d}": {"channel": f"{c}_{d}", "unit": "g", "sign": -1 if d == "x" else 1} for c in CORNERS for d in ("z", "x")}
IFM_Z_MAP = {f"VSA {c} z": {"channel": f"{c}_z", "unit": "g"} for c in CORNERS} | {"IGW L": {"channel": "rpm_L", "unit": "V"}}
IFM_X_MAP = {f"VSA {c} x": {"channel": f"{c}_x", "unit": "g"} for c in CORNERS} | {"IGW R": {"channel": "rpm_R", "unit": "V"}}


def run_profile(T: float, f_op: float = 16.0, t_on: float = 2.0, t_up: float = 3.0, t_off: float | None = None, t_down: float = 4.0):
    """Motor frequency (Hz) as a function of time, and its phase integral."""
    t_off = T - t_down - 2.0 if t_off is None else t_off

    def freq(t):
        f = np.where(t < t_on, 0.0, np.where(t < t_on + t_up, f_op * (t - t_on) / t_up, f_op))
        return np.where(t > t_off, np.maximum(f_op * (1 - (t - t_off) / t_down), 0.0), f)

    return freq


def physical(T: float, fs: float, seed: int = 0):
    """Accelerations (g) per canonical channel and falling-edge times of the motor pulses, on the rig time base."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(T * fs)) / fs
    freq = run_profile(T)
    f = freq(t)
    phase = 2 * np.pi * np.cumsum(f) / fs
    amp = (f / 16.0) ** 2
    # a resonance burst while passing ~5 Hz on the way down, for the sync to lock on
    burst = 3.0 * np.exp(-((f - 5.0) ** 2) / 0.5) * (t > T / 2)
    acc = {}
    for k, c in enumerate(CORNERS):
        for d, ph0 in (("z", 0.0), ("x", 1.2)):
            acc[f"{c}_{d}"] = (1.5 + 0.2 * k) * amp * np.sin(phase + ph0 + 0.3 * k) + burst * np.sin(2 * np.pi * 3.0 * t + k) + 0.002 * rng.standard_normal(t.size)
    rev = phase / (2 * np.pi)
    edges_idx = np.flatnonzero(np.diff(np.floor(rev)) > 0)
    edges = t[edges_idx + 1]
    return t, acc, edges


def write_test(folder: Path, *, T: float = 20.0, ifm_lag_s: float = 0.3, anomalies=(IfmAnomaly(8.0, 0.4, warp=1.05, gain=2.0),),
               clip: bool = False, ifm: bool = True, decimal: str = ".", icp_pulses: bool = False) -> Path:
    """Write one operational test (ICP catman + two IFM modules) and a manifest; return the manifest path."""
    folder.mkdir(parents=True, exist_ok=True)
    fs_hi = 12000.0
    t, acc, edges = physical(T, fs_hi)
    step = 10
    icp = {}
    for c in CORNERS:
        for d in ("z", "x"):
            v = acc[f"{c}_{d}"][::step]
            v = -v if d == "x" else v  # the ICP horizontals face -x
            icp[f"ICP {c} {d}"] = v
    if clip:
        icp["ICP F2R z"] = np.clip(icp["ICP F2R z"] * 40, -49.99, 49.99)
    units = {k: "g" for k in icp}
    if icp_pulses:           # the HBM module records the pick-up too: a reference for the IFM clock
        from pipeline.io.ifm import pulse_wave
        icp["IGW L"] = pulse_wave(np.arange(len(icp["ICP F1R z"])) / 1200.0, edges)
        units["IGW L"] = "V"
    write_catman(folder / "icp.txt", icp, 1200.0, units, decimal=decimal)
    rows = [dict(file="icp.txt", format="catman", sensor_family="ICP", fs=1200, channel_map="ICP_P" if icp_pulses else "ICP")]
    if ifm:
        z = {f"VSA {c} z": acc[f"{c}_z"] for c in CORNERS}
        x = {f"VSA {c} x": acc[f"{c}_x"] for c in CORNERS}
        # the IFM trigger came ifm_lag_s after the HBM one: its events appear earlier (it leads)
        write_ifm(folder / "ifm_z.csv", z, fs_hi, pulses={"IGW L": edges}, anomalies=anomalies, t_start=ifm_lag_s, duration_s=T - ifm_lag_s - 0.5, module="VSE_Z")
        write_ifm(folder / "ifm_x.csv", x, fs_hi, pulses={"IGW R": edges}, anomalies=anomalies, t_start=ifm_lag_s, duration_s=T - ifm_lag_s - 0.5, module="VSE_X")
        rows += [dict(file="ifm_z.csv", format="ifm", sensor_family="IFM", fs=100000, channel_map="IFM_Z"),
                 dict(file="ifm_x.csv", format="ifm", sensor_family="IFM", fs=100000, channel_map="IFM_X")]
    doc = {
        "defaults": dict(kind="operational", config=5, condition="cold", repetition=1, source="rig", screen="test_screen",
                         temperatures=dict(F1R=12.2, F1L=12.3, F2R=11.6, F2L=12.7), static_compression_mm=dict(F1R=25, F1L=29, F2R=40, F2L=36),
                         fault_corner="none", dk=dict(F1R=0, F1L=0, F2R=0, F2L=0)),
        "channel_maps": {"ICP": ICP_MAP, "ICP_P": ICP_MAP | {"IGW L": {"channel": "rpm_L", "unit": "V"}},
                         "IFM_Z": IFM_Z_MAP, "IFM_X": IFM_X_MAP},
        "files": rows,
    }
    p = folder / "manifest.yaml"
    p.write_text(yaml.safe_dump(doc, sort_keys=False, allow_unicode=True))
    return p
