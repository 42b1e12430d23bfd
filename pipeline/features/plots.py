"""One PNG per test: PSDs with peaks marked (Figure 75), polar orbits (Figure 76b), and
the stabilisation diagram of a hammer record (Figure 71)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from pipeline.features.bands import PeakBands
from pipeline.features.config import FeatureConfig
from pipeline.features.dictionary import PSD_SIGNALS
from pipeline.features.extract import extract_features
from pipeline.io.atomic import atomic_path
from pipeline.io.measurement import Measurement
from pipeline.names import CORNERS
from pipeline.plotting import pyplot


def plot_test(
    m: Measurement,
    path: str | os.PathLike,
    cfg: FeatureConfig | None = None,
    bands: PeakBands | None = None,
    *,
    signals: tuple[str, ...] = ("F1R_z", "F2R_z", "pitch_R", "roll_F2"),
) -> Path:
    """Write a PNG of one test's features and return its path.

    Rows: for each PSD phase, the displacement PSD of ``signals`` with each kept peak's
    prominence (vertical line) and half-power width (horizontal line); then the polar
    orbits of the four corners; then, for a hammer record, the stabilisation diagram.
    """
    plt = pyplot()

    cfg = cfg or FeatureConfig()
    res = extract_features(m, cfg, bands, keep_details=True)
    d = res.details
    ema = d.get("ema", {})
    n_rows = len(cfg.psd_phases) + 1 + (1 if ema.get("rbm") is not None else 0)
    fig = plt.figure(figsize=(4 * len(signals), 3.2 * n_rows))
    lo, hi = cfg.peaks.search_band
    for r, phase in enumerate(cfg.psd_phases):
        spec = d.get("psd", {}).get(phase)
        for c, sig in enumerate(signals):
            ax = fig.add_subplot(n_rows, len(signals), r * len(signals) + c + 1)
            ax.set_title(f"{phase}.{sig}", fontsize=9)
            if spec is None:
                ax.text(0.5, 0.5, res.reason(f"{phase}.{sig}") or "n/a", ha="center", wrap=True, fontsize=7)
                continue
            pk = d.get("peaks", {}).get(f"{phase}.{sig}")
            if pk is None:  # missing or bad channel: its PSD was never computed
                ax.text(0.5, 0.5, res.reason(f"{phase}.{sig}") or "", transform=ax.transAxes, ha="center",
                        fontsize=7, wrap=True)
                continue
            f, P = spec["f"], spec["P"][:, PSD_SIGNALS.index(sig)]
            sel = (f >= 0.5) & (f <= hi * 1.25)
            ax.plot(f[sel], P[sel], lw=1)
            for k in range(len(pk)):
                if np.isfinite(pk.freq[k]):
                    ax.vlines(pk.freq[k], pk.mag[k] - pk.prominence[k], pk.mag[k], color="r")
                    ax.hlines(pk.mag[k] * cfg.peaks.width_ratio, pk.left[k], pk.right[k], color="r")
                    ax.annotate(f"peak{k + 1}", (pk.freq[k], pk.mag[k]), fontsize=7)
            if bands is not None and bands.get(f"{phase}.{sig}") is not None:
                for e in bands.get(f"{phase}.{sig}")[1:-1]:
                    ax.axvline(e, color="0.6", ls=":", lw=0.8)
            ax.set_xlabel("Hz", fontsize=8)
            ax.set_ylabel("mm²/Hz", fontsize=8)
            if np.any(P[sel] > 0):          # a log axis of an all-zero PSD (a noise-free symmetric yaw) has no range
                ax.set_yscale("log")
    r0 = len(cfg.psd_phases)
    for c, corner in enumerate(CORNERS):
        ax = fig.add_subplot(n_rows, len(CORNERS), r0 * len(CORNERS) + c + 1, projection="polar")
        orb = d.get("orbit", {}).get(corner)
        ax.set_title(f"steady.{corner}", fontsize=9)
        if orb is None:
            continue
        x, z = orb
        n = min(x.size, int(5 * m.fs))  # a few seconds are enough to see the shape
        ax.plot(np.arctan2(z[:n], x[:n]), np.hypot(x[:n], z[:n]), lw=0.6)
    if ema.get("rbm") is not None:
        st = ema["rbm"].stab
        ax = fig.add_subplot(n_rows, 1, n_rows)
        ax.scatter(st.freq[~st.stable], st.order[~st.stable], s=4, c="0.7", label="pole")
        ax.scatter(st.freq[st.stable], st.order[st.stable], s=6, c="r", label="stable")
        for fn in ema["rbm"].freq:
            ax.axvline(fn, color="k", lw=0.6)
        ax.set_xlabel("Hz")
        ax.set_ylabel("model order")
        ax.legend(fontsize=7)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=90, format="png")
    plt.close(fig)
    return Path(path)
