"""The ``features`` stage's science: one measurement in, one row of features out.

One code path for simulated, rig and real measurements (thesis 3.9.4, Figure 77):

1. cut the record into start, steady and stop from the speed (rpm < 200 left out);
2. transient stream: the 8 channels and the 6 rigid-body motions, one Welch call per
   phase for all 14 signals, displacement PSD in mm²/Hz, up to 3 peaks (frequency,
   magnitude, half-power width, RMS in the width) and the PSD RMS over 1.5-20 Hz;
3. coast (below 200 rpm after the stop, to the record's end): the peaks of the first
   singular value of the 8 channels' cross-spectral matrix, with the deflection shape at
   each (FDD, :mod:`pipeline.features.ods`);
4. stationary stream: FFT double integration over 12-20 Hz, polar orbit length, width
   and angle per corner;
5. hammer records (a ``force`` channel): FRFs and modal identification.

A channel that is missing, non-finite or flagged saturated/masked inside a phase gives
NaN for every feature that would use it, and the reason is recorded; numbers are never
computed from bad data.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping

import numpy as np
import pandas as pd

from pipeline.features.bands import PeakBands, fit_bands
from pipeline.features.config import FeatureConfig
from pipeline.features.dictionary import (ODS_SIGNAL, PSD_SIGNALS, SHAPE_PREFIX, feature_columns, orbit_columns,
                                          peak_feature_names)
from pipeline.features.ods import fdd_peaks
from pipeline.features.orbit import fft_integrate, fit_ellipse, orbit_metrics
from pipeline.features.psd import MM, Peaks, band_rms, find_psd_peaks, select_peaks, welch_displacement_psd
from pipeline.io.measurement import Measurement
from pipeline.io.phases import segment_phases
from pipeline.names import CORNERS, FORCE_CHANNEL, RBM_SIGNALS, RPM_CHANNELS, SENSOR_CHANNELS

#: Column holding the JSON ``{prefix: reason}`` of a row's NaN features.
REASONS_COLUMN = "nan_reasons"


@dataclass
class FeatureResult:
    """Features of one measurement.

    Attributes
    ----------
    values : dict
        Column name -> value (floats, NaN where not computable).
    reasons : dict
        Column name or column prefix (``"stop.F1R_z"``, ``"steady.F2R"``) -> why the
        features there are NaN.
    details : dict
        Intermediate results for plots (spectra, candidate peaks, orbits), when asked.
    """

    values: dict[str, float]
    reasons: dict[str, str] = field(default_factory=dict)
    details: dict[str, Any] = field(default_factory=dict)

    def reason(self, column: str) -> str | None:
        """Why ``column`` is NaN (the reason of its longest recorded prefix), or None."""
        parts = column.split(".")
        for k in range(len(parts), 0, -1):
            r = self.reasons.get(".".join(parts[:k]))
            if r is not None:
                return r
        return None


def _rpm(channels: Mapping[str, np.ndarray]) -> np.ndarray | None:
    present = [np.asarray(channels[c], dtype=float) for c in RPM_CHANNELS if c in channels]
    if not present:
        return None
    if len(present) == 1:
        return present[0]
    a, b = present
    mean = 0.5 * (a + b)
    # Where one tacho drops out, use the other rather than losing the sample.
    gap = ~np.isfinite(mean)
    if gap.any():
        mean[gap] = np.where(np.isfinite(a[gap]), a[gap], b[gap])
    return mean


def _signal_matrix(
    channels: Mapping[str, np.ndarray],
    span: tuple[int, int],
    bad: Mapping[str, np.ndarray],
) -> tuple[np.ndarray, np.ndarray, dict[int, str]]:
    """The 14 PSD signals inside ``span``: (m, 14) float32, per-signal "has bad samples",
    and per-signal reasons for missing ones.  Only the span is copied (speed)."""
    i0, i1 = span
    X = np.zeros((i1 - i0, len(PSD_SIGNALS)), dtype=np.float32)
    B = np.zeros(len(PSD_SIGNALS), dtype=bool)
    missing: dict[int, str] = {}
    col = {}
    for j, ch in enumerate(SENSOR_CHANNELS):
        if ch not in channels:
            missing[j] = f"channel {ch} missing"
            continue
        X[:, j] = channels[ch][i0:i1]
        B[j] = not np.isfinite(X[:, j]).all() or (ch in bad and bool(np.any(bad[ch][i0:i1])))
        col[ch] = j
    for j, (name, (a, b)) in enumerate(RBM_SIGNALS.items(), start=len(SENSOR_CHANNELS)):
        lost = [c for c in (a, b) if c not in col]
        if lost:
            missing[j] = f"channel {', '.join(lost)} missing (needed by {name})"
            continue
        np.subtract(X[:, col[a]], X[:, col[b]], out=X[:, j])
        B[j] = B[col[a]] or B[col[b]]
    return X, B, missing


def _bad_reason(sig_idx: int, span: tuple[int, int], channels, bad, why: Mapping[str, str]) -> str:
    """Which source channel(s) of a signal are bad inside ``span``, and why."""
    name = PSD_SIGNALS[sig_idx]
    srcs = [name] if name in SENSOR_CHANNELS else list(RBM_SIGNALS[name])
    i0, i1 = span
    parts = []
    for ch in srcs:
        if not np.all(np.isfinite(channels[ch][i0:i1])):
            parts.append(f"{ch} has non-finite samples")
        elif ch in bad and np.any(bad[ch][i0:i1]):
            parts.append(f"{ch} {why.get(ch, 'flagged bad')}")
    return "; ".join(parts) + " inside the phase"


def _psd_phase(
    phase: str,
    span: tuple[int, int] | None,
    channels,
    bad,
    why,
    fs: float,
    cfg: FeatureConfig,
    bands: PeakBands | None,
    values: dict,
    reasons: dict,
    details: dict | None,
) -> dict[str, Peaks]:
    """PSD features of one phase into ``values``; returns candidate peaks per key."""
    names = peak_feature_names(cfg.peaks.n_peaks)
    cands: dict[str, Peaks] = {}

    def nan_out(j: int, why_text: str) -> None:
        sig = PSD_SIGNALS[j]
        for nm in names:
            values[f"{phase}.{sig}.{nm}"] = np.nan
        reasons[f"{phase}.{sig}"] = why_text

    w = cfg.welch
    if span is None or span[1] - span[0] < w.nperseg:
        text = (
            f"no {phase} phase above {cfg.min_rpm:g} rpm"
            if span is None
            else f"{phase} phase has {span[1] - span[0]} samples, fewer than one Welch block ({w.nperseg})"
        )
        for j in range(len(PSD_SIGNALS)):
            nan_out(j, text)
        return cands
    Xs, bad_any, missing = _signal_matrix(channels, span, bad)
    Xs[:, bad_any] = 0.0  # keep the single Welch call finite; these columns become NaN
    # One Welch call for all 14 signals of the phase.
    f, P = welch_displacement_psd(
        Xs, fs, nperseg=w.nperseg, noverlap=w.noverlap, nfft=w.nfft, window=w.window, axis=0, decimate=w.decimate
    )
    rms = band_rms(f, P, cfg.peaks.rms_band, axis=0)
    pk = cfg.peaks
    if details is not None:
        details.setdefault("psd", {})[phase] = {"f": f, "P": P, "span": span}
    for j, sig in enumerate(PSD_SIGNALS):
        if j in missing:
            nan_out(j, missing[j])
            continue
        if bad_any[j]:
            nan_out(j, _bad_reason(j, span, channels, bad, why))
            continue
        key = f"{phase}.{sig}"
        c = find_psd_peaks(
            f,
            P[:, j],
            search_band=pk.search_band,
            width_ratio=pk.width_ratio,
            min_rel_prominence=pk.min_rel_prominence,
            n_candidates=pk.n_candidates,
        )
        cands[key] = c
        edges = bands.get(key) if bands is not None else None
        sel = select_peaks(c, pk.n_peaks, edges=edges, order=cfg.align)
        for k in range(pk.n_peaks):
            for feat in ("freq", "mag", "width", "rms"):
                values[f"{key}.peak{k + 1}.{feat}"] = float(getattr(sel, feat)[k])
            if not np.isfinite(sel.freq[k]):
                reasons[f"{key}.peak{k + 1}"] = (
                    "no peak in this frequency band" if edges is not None else f"only {len(c)} peak(s) found"
                )
        values[f"{key}.psd_rms"] = float(rms[j])
        if details is not None:
            details.setdefault("peaks", {})[key] = sel
    return cands


def _ods_span(phase: str, spans, n: int) -> tuple[int, int] | None:
    """Samples of an FDD phase: a PSD phase's own span, or the coast after the stop phase."""
    if phase != "coast":
        return spans.as_dict()[phase]
    return None if spans.stop is None or spans.stop[1] >= n else (spans.stop[1], n)


def _ods_phase(phase: str, span: tuple[int, int] | None, channels, bad, why, fs: float, cfg: FeatureConfig,
               values: dict, reasons: dict, details: dict | None) -> None:
    """FDD peaks and deflection shapes of one phase into ``values`` (NaN already there)."""
    key = f"{phase}.{ODS_SIGNAL}"
    w, oc = cfg.welch, cfg.ods
    if span is None or span[1] - span[0] < oc.nperseg:
        reasons[key] = (f"no {phase} phase" if span is None else
                        f"{phase} phase has {span[1] - span[0]} samples, fewer than one FDD block ({oc.nperseg})")
        return
    i0, i1 = span
    good, lost = [], []
    for ch in SENSOR_CHANNELS:
        if ch not in channels:
            lost.append((ch, f"channel {ch} missing"))
            continue
        seg = channels[ch][i0:i1]
        if not np.all(np.isfinite(seg)):
            lost.append((ch, f"{ch} has non-finite samples inside the phase"))
        elif ch in bad and np.any(bad[ch][i0:i1]):
            lost.append((ch, f"{ch} {why.get(ch, 'flagged bad')} inside the phase"))
        else:
            good.append(ch)
    if len(good) < 2:
        reasons[key] = f"fewer than 2 usable sensor channels in the {phase} phase (shapes need two)"
        return
    X = np.stack([np.asarray(channels[ch][i0:i1], dtype=np.float32) for ch in good], axis=1)
    pk = cfg.peaks
    sel, shapes, spectrum = fdd_peaks(
        X, fs, n_peaks=oc.n_peaks, nperseg=oc.nperseg, noverlap=int(oc.nperseg * w.overlap),
        nfft=max(w.nfft, oc.nperseg), window=w.window, decimate=oc.decimate, search_band=oc.search_band,
        width_ratio=pk.width_ratio, min_rel_prominence=pk.min_rel_prominence, n_candidates=pk.n_candidates,
        order=cfg.align)
    for k in range(oc.n_peaks):
        slot = f"{key}.peak{k + 1}"
        for feat in ("freq", "mag", "width", "rms"):
            values[f"{slot}.{feat}"] = float(getattr(sel, feat)[k])
        for j, ch in enumerate(good):
            values[f"{slot}.{SHAPE_PREFIX}{ch}"] = float(shapes[k, j])
        if not np.isfinite(sel.freq[k]):
            reasons[slot] = "no peak of the first singular value for this slot"
        else:
            for ch, text in lost:
                reasons[f"{slot}.{SHAPE_PREFIX}{ch}"] = text
    if details is not None:
        details.setdefault("ods", {})[phase] = {**spectrum, "peaks": sel, "shapes": shapes, "channels": good}


def _orbits(
    span: tuple[int, int] | None,
    rpm_op: float,
    channels,
    bad,
    why,
    fs: float,
    cfg: FeatureConfig,
    values: dict,
    reasons: dict,
    details: dict | None,
) -> None:
    oc = cfg.orbit
    cols = orbit_columns()
    for c in cols:
        values[c] = np.nan
    if span is None:
        for corner in CORNERS:
            reasons[f"steady.{corner}"] = "no steady phase"
        return
    i0, i1 = span
    trim = int(round(oc.trim_s * fs))
    if i1 - i0 <= 2 * trim + int(4 * fs * 60.0 / max(rpm_op, 1.0)):
        for corner in CORNERS:
            reasons[f"steady.{corner}"] = f"steady phase too short ({(i1 - i0) / fs:.2f} s)"
        return
    usable, stack = [], []  # stack: (x, z) rows of usable corners, each contiguous
    for corner in CORNERS:
        chx, chz = f"{corner}_x", f"{corner}_z"
        lost = [ch for ch in (chx, chz) if ch not in channels]
        if lost:
            reasons[f"steady.{corner}"] = f"channel {', '.join(lost)} missing"
            continue
        problems = []
        for ch in (chx, chz):
            seg = np.asarray(channels[ch][i0:i1], dtype=np.float32)
            if not np.all(np.isfinite(seg)):
                problems.append(f"{ch} has non-finite samples")
            elif ch in bad and np.any(np.asarray(bad[ch])[i0:i1]):
                problems.append(f"{ch} {why.get(ch, 'flagged bad')}")
            stack.append(seg)
        if problems:
            del stack[-2:]
            reasons[f"steady.{corner}"] = "; ".join(problems) + " inside the steady phase"
            continue
        usable.append(corner)
    if not usable:
        return
    # One FFT call for every usable channel (x, z per corner, interleaved), along the
    # contiguous last axis.
    D = fft_integrate(np.stack(stack), fs, band=oc.band, axis=-1)
    D = D[:, trim : D.shape[1] - trim] * np.float32(MM)
    f_op = rpm_op / 60.0
    for k, corner in enumerate(usable):
        x, z = D[2 * k], D[2 * k + 1]
        if oc.method == "ellipse":
            o = fit_ellipse(x, z).orbit
        elif oc.method == "polar":
            o = orbit_metrics(x, z, fs, f_op, peak_distance=oc.peak_distance)
        else:
            raise ValueError(f"orbit.method must be 'polar' or 'ellipse', got {oc.method!r}")
        values[f"steady.{corner}.orbit_length"] = o.length
        values[f"steady.{corner}.orbit_width"] = o.width
        values[f"steady.{corner}.orbit_angle"] = o.angle
        if not np.isfinite(o.length):
            reasons[f"steady.{corner}"] = "fewer than two radius maxima/minima"
        if details is not None:
            details.setdefault("orbit", {})[corner] = (x, z)


def features_from_arrays(
    channels: Mapping[str, np.ndarray],
    fs: float,
    cfg: FeatureConfig | None = None,
    *,
    bad: Mapping[str, np.ndarray] | None = None,
    bad_why: Mapping[str, str] | None = None,
    bands: PeakBands | None = None,
    keep_details: bool = False,
    _cands: dict | None = None,
) -> FeatureResult:
    """Features straight from arrays (no DataFrame needed, e.g. a simulated run).

    Parameters
    ----------
    channels : mapping name -> ndarray, shape (n,)
        Sensor channels (m/s², names from :data:`pipeline.names.SENSOR_CHANNELS`) and
        ``rpm_L`` and/or ``rpm_R`` (rpm); their mean sets the phases.  Missing sensor
        channels give NaN features with a reason.
    fs : float
        Sampling rate, Hz.
    cfg : FeatureConfig, optional
        Recipe; thesis defaults.
    bad : mapping name -> bool ndarray, shape (n,), optional
        Samples not to be trusted (saturated or masked).
    bad_why : mapping name -> str, optional
        Text for the reason (e.g. ``"saturated in 12.0-13.5 s"``).
    bands : PeakBands, optional
        Peak bands from a baseline set; without them peaks are slotted by ``cfg.align``.
    keep_details : bool
        Keep spectra, peaks and orbits in ``details`` (for plots).

    Returns
    -------
    FeatureResult
        ``values`` holds every column of :func:`~pipeline.features.dictionary.feature_columns`.
    """
    cfg = cfg or FeatureConfig()
    bad = bad or {}
    why = dict(bad_why or {})
    values: dict[str, float] = {c: np.nan for c in feature_columns(cfg)}
    reasons: dict[str, str] = {}
    details: dict | None = {} if keep_details else None
    lengths = {np.asarray(v).shape[0] for v in channels.values()}
    if len(lengths) != 1:
        raise ValueError(f"channels differ in length: {sorted(lengths)}")
    rpm = _rpm(channels)
    if rpm is None:
        for p in (*cfg.psd_phases, "steady", *(cfg.ods.phases if cfg.ods.enabled else ())):
            reasons[p] = f"no speed channel ({' or '.join(RPM_CHANNELS)})"
        return FeatureResult(values, reasons, details or {})
    spans = segment_phases(rpm, min_rpm=cfg.min_rpm, steady_tol=cfg.steady_tol)
    if details is not None:
        details["spans"] = spans
    for phase in cfg.psd_phases:
        c = _psd_phase(phase, spans.as_dict()[phase], channels, bad, why, fs, cfg, bands, values, reasons, details)
        if _cands is not None:
            _cands.update(c)
    if cfg.ods.enabled:
        n = next(iter(lengths))
        for phase in cfg.ods.phases:
            _ods_phase(phase, _ods_span(phase, spans, n), channels, bad, why, fs, cfg, values, reasons, details)
    _orbits(spans.steady, spans.rpm_op, channels, bad, why, fs, cfg, values, reasons, details)
    return FeatureResult(values, reasons, details or {})


def _measurement_inputs(m: Measurement) -> tuple[dict, dict, dict]:
    # Native dtype (float32 on disk): the PSD and orbit stacks are float32 anyway.
    channels = {c: m.data[c].to_numpy() for c in m.data.columns}
    bad, why = {}, {}
    for ch in SENSOR_CHANNELS:
        spans = {k: m.quality[k].get(ch, []) for k in ("saturated", "masked")}
        if any(spans.values()):
            bad[ch] = m.bad_mask(ch)
            why[ch] = ", ".join(
                f"{kind} in " + ", ".join(f"{t0:g}-{t1:g} s" for t0, t1 in s) for kind, s in spans.items() if s
            )
    return channels, bad, why


def extract_features(
    m: Measurement, cfg: FeatureConfig | None = None, bands: PeakBands | None = None, *, keep_details: bool = False
) -> FeatureResult:
    """Features of one canonical measurement (see :func:`features_from_arrays`).

    Saturated and masked spans in ``m.meta["quality"]`` make the features of every phase
    they touch NaN for that channel and the rigid-body motions using it.  A ``force``
    channel (hammer record) adds the ``ema.*`` features.

    Raises
    ------
    ValueError
        If ``m.fs`` differs from ``cfg.fs`` (Welch blocks are in samples).
    """
    cfg = cfg or FeatureConfig()
    if abs(m.fs - cfg.fs) > 1e-6 * cfg.fs:
        raise ValueError(f"measurement sampled at {m.fs:g} Hz, the feature recipe expects {cfg.fs:g} Hz; resample first")
    channels, bad, why = _measurement_inputs(m)
    res = features_from_arrays(channels, m.fs, cfg, bad=bad, bad_why=why, bands=bands, keep_details=keep_details)
    if FORCE_CHANNEL in channels:
        from pipeline.features.ema import ema_features

        ema = ema_features(m, cfg)
        res.values.update(ema.values)
        res.reasons.update(ema.reasons)
        if keep_details:
            res.details["ema"] = ema.details
    return res


def peak_candidates(m: Measurement, cfg: FeatureConfig | None = None) -> dict[str, Peaks]:
    """Candidate peaks per ``"<phase>.<signal>"`` of a measurement (for band fitting)."""
    cfg = cfg or FeatureConfig()
    channels, bad, why = _measurement_inputs(m)
    cands: dict[str, Peaks] = {}
    features_from_arrays(channels, m.fs, cfg, bad=bad, bad_why=why, _cands=cands)
    return cands


def fit_bands_from_measurements(baseline: Iterable[Measurement], cfg: FeatureConfig | None = None) -> PeakBands:
    """Peak bands fitted on baseline measurements (their ``n_peaks`` largest peaks)."""
    cfg = cfg or FeatureConfig()
    pooled: dict[str, list[np.ndarray]] = {}
    for m in baseline:
        for key, c in peak_candidates(m, cfg).items():
            pooled.setdefault(key, []).append(c.freq[: cfg.peaks.n_peaks])
    return fit_bands(
        pooled,
        n_bands=cfg.peaks.n_peaks,
        lo=cfg.peaks.search_band[0],
        hi=cfg.peaks.search_band[1],
        min_gap=cfg.bands.min_gap,
        min_support=cfg.bands.min_support,
    )


def _meta_columns(meta: Mapping[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in meta.items():
        if k == "quality":
            continue
        if isinstance(v, Mapping):
            for k2, v2 in v.items():
                name = str(k2) if k == "labels" else f"{k}.{k2}"
                if isinstance(v2, (str, int, float, bool, np.generic)) or v2 is None:
                    out[name] = v2
        elif isinstance(v, (str, int, float, bool, np.generic)) or v is None:
            out[k] = v
    return out


def extract_table(
    measurements: Iterable[Measurement],
    cfg: FeatureConfig | None = None,
    bands: PeakBands | None = None,
    *,
    ids: Iterable[str] | None = None,
    errors: str = "record",
) -> pd.DataFrame:
    """One row per measurement: metadata/label columns, then the feature columns.

    Parameters
    ----------
    measurements : iterable of Measurement
    cfg : FeatureConfig, optional
    bands : PeakBands, optional
        From :func:`fit_bands_from_measurements` on the baseline set.
    ids : iterable of str, optional
        Run/test identifiers, stored in column ``id``.
    errors : {"record", "raise"}
        ``"record"``: a measurement that fails gets NaN features and its error in
        :data:`REASONS_COLUMN`, and the batch goes on.

    Returns
    -------
    pandas.DataFrame
        Feature columns are float64; :data:`REASONS_COLUMN` holds JSON ``{prefix: reason}``.
    """
    cfg = cfg or FeatureConfig()
    rows = []
    ids = list(ids) if ids is not None else None
    any_ema = False
    for i, m in enumerate(measurements):
        try:
            res = extract_features(m, cfg, bands)
        except Exception as exc:  # noqa: BLE001 - the batch goes on, the failure is reported
            if errors == "raise":
                raise
            res = FeatureResult({c: np.nan for c in feature_columns(cfg)}, {"*": f"error: {exc}"})
        any_ema |= any(k.startswith("ema.") for k in res.values)
        row = _meta_columns(m.meta)
        row["id"] = ids[i] if ids is not None else m.meta.get("id", str(i))
        row.update(res.values)
        row[REASONS_COLUMN] = json.dumps(res.reasons, sort_keys=True)
        rows.append(row)
    feats = feature_columns(cfg, ema=any_ema)
    df = pd.DataFrame(rows)
    for c in feats:
        if c not in df:
            df[c] = np.nan
    meta_cols = ["id"] + [c for c in df.columns if c not in feats and c not in ("id", REASONS_COLUMN)]
    df = df[meta_cols + feats + [REASONS_COLUMN]]
    df[feats] = df[feats].astype(float)
    return df


def write_feature_table(df: pd.DataFrame, path: str | os.PathLike, cfg: FeatureConfig | None = None) -> Path:
    """Write a feature table as Parquet, atomically, with the config in its metadata."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from pipeline.io.atomic import atomic_path

    table = pa.Table.from_pandas(df, preserve_index=False)
    meta = dict(table.schema.metadata or {})
    meta[b"screenwatch.features"] = json.dumps((cfg or FeatureConfig()).to_dict()).encode()
    table = table.replace_schema_metadata(meta)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp, compression="zstd")
    return Path(path)


def baseline_rows(df: pd.DataFrame, cfg: FeatureConfig | None = None) -> pd.DataFrame:
    """Rows of a table that count as baseline (``cfg.bands.baseline_query``)."""
    cfg = cfg or FeatureConfig()
    return df.query(cfg.bands.baseline_query)


__all__ = [
    "FeatureResult",
    "REASONS_COLUMN",
    "baseline_rows",
    "extract_features",
    "extract_table",
    "features_from_arrays",
    "fit_bands_from_measurements",
    "peak_candidates",
    "write_feature_table",
]
