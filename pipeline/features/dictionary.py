"""Feature column names and the data dictionary, from one table.

Column names are ``<phase>.<signal>.<feature>`` (DESIGN.md).  The extractor names its
outputs only through :func:`psd_columns`, :func:`orbit_columns` and :func:`ema_columns`,
and :func:`data_dictionary` describes exactly those names, so the two never drift apart.
"""

from __future__ import annotations

import pandas as pd

from pipeline.names import CORNERS, RBM_SIGNALS, SENSOR_CHANNELS

#: PSD signals in column order: the 8 sensor channels, then the 6 rigid-body motions.
PSD_SIGNALS: tuple[str, ...] = SENSOR_CHANNELS + tuple(RBM_SIGNALS)

#: Per-peak features: name -> (unit, description).
PEAK_FEATURES: dict[str, tuple[str, str]] = {
    "freq": ("Hz", "frequency of the peak"),
    "mag": ("mm²/Hz", "displacement PSD at the peak"),
    "width": ("Hz", "peak width where the PSD falls to peak/√2 (half-power point)"),
    "rms": ("mm", "RMS displacement within the peak's half-power width"),
}
PSD_RMS = ("psd_rms", "mm", "RMS displacement of the PSD over {lo:g}-{hi:g} Hz")

#: Signal name of the FDD columns, ``<phase>.ods.peakN.<feature>`` (:mod:`pipeline.features.ods`).
ODS_SIGNAL = "ods"
#: Prefix of an FDD shape component: ``<phase>.ods.peakN.shape_<channel>``.
SHAPE_PREFIX = "shape_"

ORBIT_FEATURES: dict[str, tuple[str, str]] = {
    "orbit_length": ("mm", "orbit major axis end to end: mean sum of successive radius maxima"),
    "orbit_width": ("mm", "orbit minor axis end to end: mean sum of successive radius minima"),
    "orbit_angle": ("deg", "direction of the orbit's major axis from horizontal (+x) towards up (+z)"),
}

EMA_FEATURES: dict[str, tuple[str, str]] = {
    "freq": ("Hz", "natural frequency"),
    "damping": ("1", "damping ratio (fraction of critical)"),
}


def peak_feature_names(n_peaks: int = 3) -> list[str]:
    """``peak1.freq ... peakN.rms, psd_rms`` (4 N + 1 names)."""
    return [f"peak{k}.{feat}" for k in range(1, n_peaks + 1) for feat in PEAK_FEATURES] + [PSD_RMS[0]]


def psd_columns(phases=("start", "stop"), signals=PSD_SIGNALS, n_peaks: int = 3) -> list[str]:
    """PSD feature columns, ``<phase>.<signal>.<feature>``."""
    return [f"{p}.{s}.{feat}" for p in phases for s in signals for feat in peak_feature_names(n_peaks)]


def ods_columns(phases=("coast",), n_peaks: int = 3, channels=SENSOR_CHANNELS) -> list[str]:
    """FDD columns: per phase and peak of the first singular value, its peak features and
    the deflection shape, ``<phase>.ods.peakN.freq`` ... ``<phase>.ods.peakN.shape_F1R_z``."""
    per_peak = list(PEAK_FEATURES) + [f"{SHAPE_PREFIX}{c}" for c in channels]
    return [f"{p}.{ODS_SIGNAL}.peak{k}.{feat}" for p in phases for k in range(1, n_peaks + 1) for feat in per_peak]


def orbit_columns(corners=CORNERS) -> list[str]:
    """Steady orbit columns, ``steady.<corner>.orbit_*``."""
    return [f"steady.{c}.{feat}" for c in corners for feat in ORBIT_FEATURES]


def ema_columns(n_rbm: int = 4, n_flex: int = 0) -> list[str]:
    """EMA columns, ``ema.rbmN.freq``, ``ema.rbmN.damping``, ``ema.flexN.*``."""
    slots = [f"rbm{k}" for k in range(1, n_rbm + 1)] + [f"flex{k}" for k in range(1, n_flex + 1)]
    return [f"ema.{s}.{feat}" for s in slots for feat in EMA_FEATURES]


def feature_columns(cfg=None, *, ema: bool = False) -> list[str]:
    """All feature columns of a config, in table order.

    412 with the defaults: 364 PSD, 12 orbit and 36 coast FDD; ``ema=True`` adds the EMA columns.
    """
    from pipeline.features.config import FeatureConfig

    cfg = cfg or FeatureConfig()
    cols = psd_columns(cfg.psd_phases, PSD_SIGNALS, cfg.peaks.n_peaks) + orbit_columns()
    if cfg.ods.enabled:
        cols += ods_columns(cfg.ods.phases, cfg.ods.n_peaks)
    if ema:
        cols += ema_columns(cfg.ema.n_rbm_modes, cfg.ema.n_flex_modes)
    return cols


def _signal_text(sig: str) -> str:
    if sig in RBM_SIGNALS:
        a, b = RBM_SIGNALS[sig]
        return f"rigid-body motion {sig} = {a} - {b}"
    return f"sensor channel {sig}"


def data_dictionary(cfg=None, *, ema: bool = True) -> pd.DataFrame:
    """Name, unit and description of every feature column.

    Parameters
    ----------
    cfg : FeatureConfig, optional
        Recipe (band limits and peak count appear in the descriptions).
    ema : bool
        Include the EMA columns (present only for hammer records).

    Returns
    -------
    pandas.DataFrame
        Columns ``name, unit, description``, one row per feature column.
    """
    from pipeline.features.config import FeatureConfig

    cfg = cfg or FeatureConfig()
    lo, hi = cfg.peaks.rms_band
    rows = []
    for col in feature_columns(cfg, ema=ema):
        phase, rest = col.split(".", 1)
        if phase == "ema":
            slot, feat = rest.split(".")
            kind = "rigid-body" if slot.startswith("rbm") else "flexible"
            rng = cfg.ema.rbm_range if kind == "rigid-body" else cfg.ema.flex_range
            unit, text = EMA_FEATURES[feat]
            desc = f"hammer EMA, {kind} mode {slot}, fitted in {rng[0]:g}-{rng[1]:g} Hz: {text}"
        elif phase == "steady":
            corner, feat = rest.split(".")
            unit, text = ORBIT_FEATURES[feat]
            desc = (
                f"steady phase, corner {corner}: {text}; displacement from {corner}_x/{corner}_z "
                f"integrated by FFT over {cfg.orbit.band[0]:g}-{cfg.orbit.band[1]:g} Hz"
            )
        elif rest.startswith(ODS_SIGNAL + "."):
            _, slot, feat = rest.split(".")
            span = (f"below {cfg.min_rpm:g} rpm after the stop phase, to the record's end" if phase == "coast"
                    else f"rpm ≥ {cfg.min_rpm:g}")
            where = (f"{phase} phase ({span}), {slot} of the first singular value of the 8 sensor channels' "
                     f"cross-spectral matrix (FDD, {cfg.ods.search_band[0]:g}-{cfg.ods.search_band[1]:g} Hz)")
            if feat.startswith(SHAPE_PREFIX):
                ch = feat[len(SHAPE_PREFIX):]
                unit, text = "1", (f"deflection shape at the peak, channel {ch}: signed, the largest of the "
                                   "channels = +1")
            else:
                unit, text = PEAK_FEATURES[feat]
                text = text.replace("displacement PSD", "first singular value (displacement)")
            desc = f"{where}: {text}"
        else:
            sig, feat = rest.split(".", 1)
            where = f"{phase} phase (rpm ≥ {cfg.min_rpm:g}), {_signal_text(sig)}"
            if feat == PSD_RMS[0]:
                unit, text = PSD_RMS[1], PSD_RMS[2].format(lo=lo, hi=hi)
            else:
                slot, pf = feat.split(".")
                unit, text = PEAK_FEATURES[pf]
                text = f"{slot} (frequency band {slot[4:]}): {text}"
            desc = f"{where}: {text}"
        rows.append((col, unit, desc))
    return pd.DataFrame(rows, columns=["name", "unit", "description"])
