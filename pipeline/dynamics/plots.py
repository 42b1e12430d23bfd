"""The picture of one simulated run: speed, corner motion, the F2R orbit, start/stop PSDs."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from pipeline.io.atomic import atomic_path
from pipeline.io.measurement import Measurement
from pipeline.io.phases import segment_phases
from pipeline.names import CORNERS, RPM_CHANNELS
from pipeline.plotting import pyplot

plt = pyplot()


def _psd(x: np.ndarray, fs: float):
    from pipeline.features.psd import welch_displacement_psd  # the thesis's Welch recipe, in one place
    return welch_displacement_psd(x, fs)


def plot_run(m: Measurement, path: str | os.PathLike) -> Path:
    """Write a 3x2 overview PNG of a run and return its path.

    Displacements are in mm, PSDs of displacement in mm²/Hz (reporting units).
    """
    t = m.t
    rpm = m.data[RPM_CHANNELS[0]].to_numpy()
    fig, ax = plt.subplots(3, 2, figsize=(13, 10))
    ax[0, 0].plot(t, m.data[RPM_CHANNELS[0]], label="rpm_L")
    ax[0, 0].plot(t, m.data[RPM_CHANNELS[1]], "--", label="rpm_R")
    ax[0, 0].set(xlabel="time [s]", ylabel="speed [rpm]", title="Exciter speed")
    ax[0, 0].legend()
    for c in CORNERS:
        ax[0, 1].plot(t, m.data[f"{c}_z"], lw=0.5, label=f"{c}_z")
    ax[0, 1].set(xlabel="time [s]", ylabel="acceleration [m/s²]", title="Vertical corner acceleration")
    ax[0, 1].legend(ncol=4, fontsize=8)
    has_disp = f"{CORNERS[0]}_z_disp" in m.data
    if has_disp:
        for c in CORNERS:
            ax[1, 0].plot(t, 1000 * m.data[f"{c}_z_disp"], lw=0.5, label=f"{c}_z")
        ax[1, 0].set(xlabel="time [s]", ylabel="displacement [mm]",
                     title="Vertical corner displacement (0 = unloaded isolator)")
        ax[1, 0].legend(ncol=4, fontsize=8)
        for c in CORNERS:
            ax[1, 1].plot(t, 1000 * m.data[f"{c}_x_disp"], lw=0.5, label=f"{c}_x")
        ax[1, 1].set(xlabel="time [s]", ylabel="displacement [mm]", title="Horizontal corner displacement")
        ax[1, 1].legend(ncol=4, fontsize=8)
    spans = segment_phases(rpm)
    if has_disp and spans.steady:
        i0, i1 = spans.steady
        i0 = max(i0, i1 - int(2 * m.fs))
        x = 1000 * m.data["F2R_x_disp"].to_numpy()[i0:i1]
        z = 1000 * m.data["F2R_z_disp"].to_numpy()[i0:i1]
        ax[2, 0].plot(x - x.mean(), z - z.mean(), lw=0.8)
        ax[2, 0].set(xlabel="x [mm]", ylabel="z [mm]", title="F2R steady orbit (last 2 s, mean removed)")
        ax[2, 0].set_aspect("equal", adjustable="datalim")
    for phase, style in (("start", "-"), ("stop", "--")):
        span = getattr(spans, phase)
        if span is None:
            continue
        seg = m.data["F2R_z"].to_numpy()[span[0]:span[1]]
        f, P = _psd(seg, m.fs)
        keep = (f > 0.5) & (f < 30)
        ax[2, 1].semilogy(f[keep], P[keep], style, label=f"{phase} F2R_z")
    ax[2, 1].set(xlabel="frequency [Hz]", ylabel="displacement PSD [mm²/Hz]",
                 title="Transient PSDs (rpm ≥ 200)")
    ax[2, 1].legend()
    title = f"{m.meta.get('screen', '')} / {m.meta.get('isolators', {}).get('F2R', {}).get('kind', '')}"
    fig.suptitle(f"Simulated run: {title}")
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=90, format="png")
    plt.close(fig)
    return Path(path)
