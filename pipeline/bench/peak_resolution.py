"""The peak-resolution study: how finely a PSD peak's frequency follows one isolator's stiffness.

The sensitivity sweeps (``data/sim/waveforms/sens-*``) change one corner's stiffness, or all
four, from -25 % to +25 % in 5 % steps, with no noise, scatter or nuisance.  For every
``*.freq`` feature that follows a sweep, this study fits a quadratic in Δk and reads the
scatter about it in units of Δk: the smallest stiffness change the feature can resolve
by itself.  It extracts every waveform twice, with the peak at the Welch grid's bin
(``features.peaks.interpolate=false``, the thesis's reading) and at the log-parabolic
vertex between bins (:func:`pipeline.features.psd.log_parabolic_vertex`, the default).
Peaks that swap slots along a sweep inflate both readings alike; the medians are
robust to them.

``python -m pipeline.bench peak-resolution`` writes ``reports/bench/peak-resolution.json``.
A feature study, run by hand like the benchmarks; no DVC stage.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from pipeline.names import CORNERS

#: A feature moving less than this (Hz per unit Δk) at Δk = 0 does not follow the sweep.
MIN_SLOPE_HZ = 1e-3
#: A fit needs at least this many of a sweep's 11 points.
MIN_POINTS = 9


def dk_resolution(dk, freq) -> tuple[float, float] | None:
    """Scatter of ``freq`` about a quadratic in ``dk``, in units of ``dk``, and the slope.

    Parameters
    ----------
    dk : array-like of float, shape (n,)
        Stiffness change of the sweep's corner(s), fraction.
    freq : array-like of float, shape (n,)
        One peak-frequency feature, Hz; NaN where the run has no such peak.

    Returns
    -------
    (resolution, slope) or None
        ``resolution``: RMS residual / |slope at Δk = 0| (fraction of stiffness);
        ``slope``: Hz per unit Δk.  None when fewer than :data:`MIN_POINTS` values are
        finite or the slope is under :data:`MIN_SLOPE_HZ`.
    """
    x, y = np.asarray(dk, dtype=float), np.asarray(freq, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < MIN_POINTS:
        return None
    p = np.polyfit(x[ok], y[ok], 2)
    slope = abs(float(np.polyval(np.polyder(p), 0.0)))
    if slope < MIN_SLOPE_HZ:
        return None
    return float(np.std(y[ok] - np.polyval(p, x[ok])) / slope), slope


def _sweep_table() -> pd.DataFrame:
    from pipeline.config import compose, to_dict
    from pipeline.features.config import FeatureConfig
    from pipeline.features.extract import extract_features
    from pipeline.io.measurement import read_measurement
    from pipeline.paths import resolve

    cfg = to_dict(compose([]))
    fine = FeatureConfig.from_dict(cfg["features"])
    fine = dataclasses.replace(fine, peaks=dataclasses.replace(fine.peaks, interpolate=True))
    grid = dataclasses.replace(fine, peaks=dataclasses.replace(fine.peaks, interpolate=False))
    sim = resolve(cfg["paths"]["sim"])
    runs = pd.read_parquet(sim / "runs.parquet")
    runs = runs[runs["dataset"] == "sensitivity"]
    rows = []
    for _, r in runs.iterrows():
        m = read_measurement(sim / "waveforms" / f"{r['run_id']}.parquet")
        dk = max((float(r[f"dk_{c}"]) for c in CORNERS), key=abs)
        for how, fc in (("grid", grid), ("interpolated", fine)):
            values = extract_features(m, fc).values
            rows.append({"preset": r["preset"], "sweep": r["sweep"], "how": how, "dk": dk,
                         **{k: v for k, v in values.items() if k.endswith(".freq")}})
    return pd.DataFrame(rows)


def run() -> dict:
    t = _sweep_table()
    out: dict = {}
    for how, th in t.groupby("how"):
        res = []
        for (preset, sweep), g in th[th["sweep"] != "baseline"].groupby(["preset", "sweep"]):
            g = pd.concat([g, th[(th["preset"] == preset) & (th["sweep"] == "baseline")]])
            for col in (c for c in g.columns if c.endswith(".freq")):
                r = dk_resolution(g["dk"], g[col])
                if r is not None:
                    res.append({"preset": preset, "sweep": sweep, "feature": col, "resolution": r[0]})
        d = pd.DataFrame(res)
        out[how] = {"n_feature_sweeps": len(d),
                    "median_resolution_pct": 100 * float(d["resolution"].median()),
                    "share_resolving_8pct": float((2 * d["resolution"] < 0.08).mean()),
                    "median_resolution_pct_by_preset": {p: 100 * float(v) for p, v in
                                                        d.groupby("preset")["resolution"].median().items()}}
        print(f"{how}: {len(d)} feature-sweeps, median resolution {out[how]['median_resolution_pct']:.2f} % dk, "
              f"{100 * out[how]['share_resolving_8pct']:.0f} % resolve an 8 % change at 2 sigma", flush=True)
    return out
