"""The ingest stage: vendor files of a manifest -> canonical measurements + index + report.

``ingest(manifest, out_dir)`` reads every file the manifest lists, conditions it
(thesis 3.9: units and directions, IFM low-pass + resampling on the true clock, anomaly
masking, synchronisation to the HBM streams, rpm from pulses, ICP saturation flags),
groups the files of one test, and writes one canonical measurement per test and sensor
family. A file that cannot be read is refused with the reason; the others go on.
"""

from __future__ import annotations

import json
import os
import time
from collections import OrderedDict
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import pandas as pd

from pipeline.io import conditioning as cond
from pipeline.io.atomic import atomic_path, write_text
from pipeline.io.catman import read_catman
from pipeline.io.config import IngestConfig
from pipeline.io.errors import InputError
from pipeline.io.ifm import read_ifm
from pipeline.io.manifest import ManifestEntry, load_manifest, normalise_unit, unit_factor
from pipeline.io.measurement import Measurement, write_measurement
from pipeline.io.phases import segment_phases
from pipeline.names import RPM_CHANNELS, SENSOR_CHANNELS

HBM_FORMATS = ("catman",)


#: The table of measurements ingest writes beside them (``features`` reads it; scoring skips it).
INDEX_FILE = "index.parquet"


@dataclass
class Stream:
    """One vendor file after conditioning, at the target rate, before grouping."""

    entry: ManifestEntry
    data: dict[str, np.ndarray]  # canonical channel -> samples (SI) at fs
    fs: float
    masked: dict[str, list[tuple[float, float]]] = field(default_factory=dict)
    notes: dict[str, Any] = field(default_factory=dict)
    recorded: str | None = None  # when the vendor file says the record started, ISO 8601 local time

    @property
    def n(self) -> int:
        return max((len(v) for v in self.data.values()), default=0)


@dataclass
class IngestReport:
    """What ingest did: per file read or refused (and why), lags, masks, flags."""

    manifest: str
    out_dir: str
    files: list[dict[str, Any]] = field(default_factory=list)
    measurements: list[dict[str, Any]] = field(default_factory=list)
    refused: list[dict[str, Any]] = field(default_factory=list)
    removed: list[str] = field(default_factory=list)  #: the last run's measurements this run did not write again
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        """True when no file (and no manifest row) was refused."""
        return not self.refused

    def to_dict(self, timings: bool = True) -> dict[str, Any]:
        """The report; ``timings=False`` leaves out the wall-clock seconds (total and per file),
        as the files written beside the measurements do, so a rerun reproduces them byte for byte."""
        files = self.files if timings else [{k: v for k, v in f.items() if k != "seconds"} for f in self.files]
        return {"manifest": self.manifest, "out_dir": self.out_dir, "ok": self.ok,
                **({"seconds": round(self.seconds, 3)} if timings else {}),
                "n_files": len(self.files), "n_refused": len(self.refused), "n_measurements": len(self.measurements),
                "files": files, "measurements": self.measurements, "refused": self.refused,
                **({"removed": self.removed} if self.removed else {})}  # fmt: skip

    def to_markdown(self) -> str:
        lines = ["# Ingest report", "", f"Manifest: `{self.manifest}`  ", f"Output: `{self.out_dir}`  ",
                 f"Files read: {sum(f['status'] == 'read' for f in self.files)}, refused: {len(self.refused)}, "
                 f"measurements written: {len(self.measurements)}", ""]  # fmt: skip
        if self.removed:
            lines += [f"Removed, as the last run's and not written again: {', '.join(self.removed)}", ""]
        if self.refused:
            lines += ["## Refused", "", "| file | line | problem |", "|---|---|---|"]
            for r in self.refused:
                lines.append(f"| `{r['path']}` | {r['line'] if r['line'] is not None else ''} | {r['problem']} |")
            lines.append("")
        lines += ["## Measurements", "", "| measurement | family | kind | lag (samples) | masked spans | saturated channels |", "|---|---|---|---|---|---|"]
        for m in self.measurements:
            lag = m.get("lag_samples")
            lines.append(f"| `{m['file']}` | {m['sensor_family']} | {m['kind']} | {'' if lag is None else lag} | "
                         f"{m.get('n_masked_spans', 0)} | {', '.join(m.get('saturated_channels', []))} |")  # fmt: skip
        return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- per file


def _iso(when) -> str | None:
    return None if when is None else when.isoformat(timespec="seconds")


def _unit_for(entry: ManifestEntry, spec, file_unit: str, path: Path, line: int | None) -> str:
    fu = (file_unit or "").strip()
    if spec.unit is not None and fu:
        try:
            same = unit_factor(fu, spec.kind) == unit_factor(spec.unit, spec.kind)
        except KeyError:
            same = normalise_unit(fu) == normalise_unit(spec.unit)
        if not same:
            raise InputError(path, f"channel {spec.vendor!r} is in {fu!r} but the manifest says {spec.unit!r}", line=line)
    unit = spec.unit if spec.unit is not None else fu
    try:
        unit_factor(unit, spec.kind)
    except KeyError:
        raise InputError(path, f"channel {spec.vendor!r}: unit {unit!r} is not a known {spec.kind} unit", line=line) from None
    return unit


def _speed(x: np.ndarray, unit: str, fs_raw: float, t_out: np.ndarray, cfg: IngestConfig,
           t0: float = 0.0) -> tuple[np.ndarray, np.ndarray | None]:
    """rpm at ``t_out`` from a speed channel (rpm/Hz values, or a pulse train), and the pulse times."""
    f = unit_factor(unit, "speed")
    if f is not None:
        t_raw = t0 + np.arange(len(x)) / fs_raw
        return np.interp(t_out, t_raw, x * f), None
    edges = cond.pulse_edges(x, fs_raw, threshold_fraction=cfg.speed.threshold_fraction, edge=cfg.speed.edge, t0=t0)
    return cond.rpm_from_edges(edges, t_out, pulses_per_rev=cfg.speed.pulses_per_rev, max_period_s=cfg.speed.max_period_s), edges


def read_catman_stream(entry: ManifestEntry, cfg: IngestConfig) -> Stream:
    """Read and condition one catman file into a :class:`Stream` at ``cfg.target_fs``."""
    cf = read_catman(entry.path, decimal=entry.decimal, separator=entry.separator, expected_fs=entry.fs,
                     fs_tolerance=cfg.fs_tolerance, maxlines_tolerance=cfg.catman.maxlines_tolerance)  # fmt: skip
    fs_file = cf.fs
    if cf.n_samples < 2 or not fs_file:
        raise InputError(entry.path, f"only {cf.n_samples} sample row(s); nothing to condition", line=cf.first_data_line)
    t = cf.time - cf.time[0] if cf.time_index is not None else np.arange(cf.n_samples) / fs_file
    fs = cfg.target_fs
    m = int(np.floor(t[-1] * fs + 1e-6)) + 1
    t_out = np.arange(m) / fs
    data: dict[str, np.ndarray] = {}
    notes: dict[str, Any] = {"fs_file": fs_file, "rows": cf.n_samples, "gaps": [list(g) for g in cf.gaps]}
    uniform = not cf.gaps and abs(fs_file - fs) <= 1e-6 * fs
    for spec in entry.channels:
        try:
            col = cf.index(spec.vendor)
        except KeyError:
            raise InputError(entry.path, f"channel {spec.vendor!r} (-> {spec.channel}) missing; the file has {[c.name for c in cf.channels]}",
                             line=cf.names_line) from None  # fmt: skip
        x = cf.data[:, col]
        unit = _unit_for(entry, spec, cf.channels[col].unit, entry.path, None)
        if spec.kind == "speed":
            data[spec.channel], edges = _speed(x, unit, fs_file, t_out, cfg)
            if edges is not None:
                notes.setdefault("edges", {})[spec.channel] = edges
            continue
        y = cond.to_si(x, unit, spec.kind, spec.sign)
        if uniform:
            data[spec.channel] = y[:m]
        elif fs_file > 1.5 * fs:
            data[spec.channel] = cond.lowpass_resample(y, fs_file, fs, cutoff_hz=min(cfg.lowpass.cutoff_hz, 0.5 * fs), order=cfg.lowpass.order, t_in=t)[:m]
        else:
            data[spec.channel] = np.interp(t_out, t, y)
    s = Stream(entry, data, fs, notes=notes, recorded=_iso(cf.recorded))
    for _, t_before, t_after in cf.gaps:
        for ch in data:
            s.masked.setdefault(ch, []).append((t_before - cf.time[0], t_after - cf.time[0]))
    return s


def _with_estimated_clock(s: Stream, ref: Stream, cfg: IngestConfig) -> Stream:
    """Re-read an IFM stream of unknown clock on the clock its speed pulses imply (vs ``ref``)."""
    if s.entry.clock_hz is not None:
        return s                                   # the manifest knows the clock
    assumed = float(s.notes["clock_hz"])
    for ch, edges in (s.notes.get("edges") or {}).items():
        ref_edges = (ref.notes.get("edges") or {}).get(ch)
        if ref_edges is None:
            continue
        est = cond.clock_from_pulses(edges, ref_edges, assumed)
        if est is None:
            continue
        if abs(est / assumed - 1.0) < 2e-6:          # already right to the estimate's precision
            s.notes["clock_estimated_hz"] = est
            return s
        s2, _ = read_ifm_stream(replace(s.entry, clock_hz=est), cfg)
        s2.notes.update(clock_estimated_hz=est, clock_assumed_hz=assumed, clock_from=f"{ch} pulses vs {ref.entry.file}")
        return s2
    return s


def read_ifm_stream(entry: ManifestEntry, cfg: IngestConfig) -> tuple[Stream, dict[str, np.ndarray]]:
    """Read one IFM file; low-pass and resample on the true clock (thesis 3.9 step 2).

    Returns the stream (not yet synchronised or masked) and the raw pulse edge counts.
    """
    f = read_ifm(entry.path, decimal=entry.decimal, separator=entry.separator, expected_fs=entry.fs, fs_tolerance=cfg.fs_tolerance)
    if f.n_samples < int(0.1 * (entry.clock_hz or cfg.ifm.true_clock_hz)):
        raise InputError(entry.path, f"only {f.n_samples} samples (under 0.1 s); nothing to condition", line=f.first_data_line)
    clock = entry.clock_hz or cfg.ifm.true_clock_hz
    # The file's sample index counts ticks of the true clock, whatever rate it claims.
    t_in = None if not f.gaps else (f.sample - f.sample[0]) / clock
    n_raw = f.n_samples
    t_last = (n_raw - 1) / clock if t_in is None else float(t_in[-1])
    fs = cfg.target_fs
    m = int(np.floor(t_last * fs + 1e-9)) + 1
    t_out = np.arange(m) / fs
    acc_specs, data = [], {}
    notes: dict[str, Any] = {"clock_hz": clock, "fs_nominal": f.fs_nominal, "raw_samples": n_raw,
                             "module": entry.module or f.header.get("module"), "pulses": {}}  # fmt: skip
    for spec in entry.channels:
        try:
            col = f.index(spec.vendor)
        except KeyError:
            raise InputError(entry.path, f"channel {spec.vendor!r} (-> {spec.channel}) missing; the file has {f.names}", line=f.first_data_line - 1) from None
        unit = _unit_for(entry, spec, f.units[col], entry.path, None)
        if spec.kind == "speed":
            x = f.data[:, col]
            if t_in is not None:
                x = np.interp(np.arange(int(round(t_last * clock)) + 1) / clock, t_in, x)
            data[spec.channel], edges = _speed(x, unit, clock, t_out, cfg)
            notes["pulses"][spec.channel] = -1 if edges is None else int(edges.size)
            if edges is not None:
                notes.setdefault("edges", {})[spec.channel] = edges
        else:
            acc_specs.append((spec, col, unit_factor(unit, spec.kind) * spec.sign))
    if acc_specs:
        cols = [c for _, c, _ in acc_specs]
        scale = np.array([k for _, _, k in acc_specs])
        raw = f.data[:, cols] * scale  # units and directions first: the filter is linear
        y = cond.lowpass_resample(raw, clock, fs, cutoff_hz=cfg.lowpass.cutoff_hz, order=cfg.lowpass.order, t_in=t_in)
        for k, (spec, _, _) in enumerate(acc_specs):
            data[spec.channel] = y[:m, k]
    s = Stream(entry, data, fs, notes=notes, recorded=_iso(f.recorded))
    for line, a, b in f.gaps:
        for ch in data:  # on the record's time base, which starts at the first row's sample
            s.masked.setdefault(ch, []).append(((a - f.sample[0]) / clock, (b - f.sample[0]) / clock))
    return s, {}


# ----------------------------------------------------------------------------- groups


#: Correlation peaks within this of the best count as equally good matches (revolution aliases).
_ALIAS_TOL = 0.02


def _sync_ifm(ifm: Stream, ref: Stream | None, cfg: IngestConfig, n_out: int | None) -> dict[str, Any]:
    """Mask anomalies and shift ``ifm`` onto ``ref``'s time base, in place. Returns sync info."""
    fs = ifm.fs
    acc_ch = [c for c in ifm.data if c in SENSOR_CHANNELS]
    rpm = [ifm.data[c] for c in ifm.data if c in RPM_CHANNELS]
    acc = np.column_stack([ifm.data[c] for c in acc_ch]) if acc_ch else np.zeros((ifm.n, 0))
    common = [c for c in acc_ch if ref is not None and c in ref.data]
    info: dict[str, Any] = {"reference": None, "lag_samples": None, "lag_s": None, "peak": None, "segments": []}
    if not common:
        spans = cond.detect_ifm_anomalies(acc, fs, cfg.anomaly, rpm=rpm, min_rpm=cfg.phases.min_rpm)
        for ch in ifm.data:
            ifm.masked.setdefault(ch, []).extend(spans)
        info["anomalies"] = [list(s) for s in spans]
        if n_out is not None:
            for ch in list(ifm.data):
                ifm.data[ch], _ = cond.shift_to(ifm.data[ch], 0, n_out)
        return info
    r = np.column_stack([ref.data[c] for c in common])
    s = np.column_stack([ifm.data[c] for c in common])
    lag, peak, t_event = cond.estimate_lag(r, s, fs, cfg.sync)
    # Detect the anomalies against the reference (it does not have them), on IFM time.
    r_on_ifm, _ = cond.shift_to(r, -lag, s.shape[0])
    spans = cond.detect_ifm_anomalies(s, fs, cfg.anomaly, rpm=rpm, ref=r_on_ifm, min_rpm=cfg.phases.min_rpm)
    # Segments between anomalies each get their own lag: the stream slips at each event.
    edges = [0]
    for a, b in spans:
        edges += [int(a * fs), int(b * fs) + 1]
    edges.append(s.shape[0])
    segs = [(edges[i], edges[i + 1]) for i in range(0, len(edges) - 1, 2) if edges[i + 1] - edges[i] > int(0.5 * fs)]
    refine = max(int(round(cfg.sync.segment_refine_s * fs)), 1)
    n_out = ref.n if n_out is None else n_out
    out = {ch: np.zeros(n_out) for ch in ifm.data}
    covered = np.zeros(n_out, dtype=bool)
    prev = lag
    seg_info = []
    for a, b in segs:
        mid_ref = (a + b) // 2 - prev
        lg, pk, cands = cond.xcorr_lag(r, s, refine, center=mid_ref, half_window=(b - a) // 2, around=prev, candidates=_ALIAS_TOL)
        how = "xcorr"
        if not np.isfinite(pk) or pk < 0.5:
            lg, how = prev, "previous (no match: peak under 0.5)"
        elif len(cands) > 1:
            # Steady running is periodic: the match one revolution off is as good. An
            # anomaly only ever skips physical time forward (the lag drops by the slip),
            # so take the alias with the smallest slip >= 0 (within 2 samples).
            fwd = [c for c in cands if c[0] <= prev + 2]
            if seg_info and fwd:
                lg, pk = max(fwd)
                how = f"smallest forward slip of {len(cands)} revolution aliases {sorted(c[0] for c in cands)}"
            else:
                lg, how = prev, f"previous (ambiguous: {len(cands)} revolution aliases {sorted(c[0] for c in cands)})"
        seg = {"t0": a / fs, "t1": b / fs, "lag_samples": int(lg), "peak": round(float(pk), 4)}
        if how != "xcorr":
            seg["lag_from"] = how
        seg_info.append(seg)
        j0, j1 = max(a - lg, 0), min(b - lg, n_out)
        if j1 > j0:
            for ch in ifm.data:
                out[ch][j0:j1] = ifm.data[ch][j0 + lg : j1 + lg]
            covered[j0:j1] = True
        prev = lg
    ifm.data = out
    masked_out: list[tuple[float, float]] = []
    for i, (a, b) in enumerate(spans):
        lg = seg_info[i]["lag_samples"] if i < len(seg_info) else lag
        masked_out.append((max(a - lg / fs, 0.0), max(b - lg / fs, 0.0)))
    masked_out += cond.mask_to_spans(~covered, fs)
    old = ifm.masked
    ifm.masked = {}
    for ch in ifm.data:
        ifm.masked[ch] = [(max(a - lag / fs, 0.0), max(b - lag / fs, 0.0)) for a, b in old.get(ch, [])] + masked_out
    info.update({"reference": ref.entry.file, "lag_samples": int(lag), "lag_s": lag / fs, "peak": round(float(peak), 4),
                 "event_t_s": round(t_event, 4), "segments": seg_info, "anomalies": [list(x) for x in spans]})  # fmt: skip
    return info


def _meta(entries: list[ManifestEntry], family: str, kind: str) -> dict[str, Any]:
    e = entries[0]
    meta: dict[str, Any] = {
        "source": e.source, "screen": e.screen, "isolators": e.isolators, "config": e.config,
        "condition": e.condition, "repetition": e.repetition, "kind": kind, "sensor_family": family,
        "temperatures": e.temperatures, "motor_temperatures": e.motor_temperatures,
        "weight_setting": e.weight_setting, "static_compression_m": e.static_compression_m, "files": [x.file for x in entries],
        "test_id": e.test_id,
    }  # fmt: skip
    if e.fault_corner is not None:
        meta["fault_corner"] = e.fault_corner
    for corner, v in e.dk.items():
        meta[f"dk_{corner}"] = v
    return meta


def _drop_clashing(streams: list[Stream], family: str, rep: IngestReport) -> list[Stream]:
    """The streams of one test and family, less any that repeats a channel an earlier file
    of it carries (a file listed twice, or two files under one test key): that file is
    refused, naming the file it clashes with, and the rest make the measurement."""
    owner: dict[str, str] = {}
    kept = []
    for s in streams:
        clash = sorted(c for c in s.data if c in owner)
        if clash:
            err = InputError(s.entry.path, f"channels {clash} of test {s.entry.test_id} ({family}) already come from "
                                           f"{owner[clash[0]]}: listed twice in the manifest?")
            rep.refused.append({**err.as_dict(), "manifest_line": s.entry.line})
            for f in rep.files:
                if f["file"] == s.entry.file and f["status"] == "read":
                    f.update(status="refused", error=str(err))
                    break
            continue
        owner.update({c: s.entry.file for c in s.data})
        kept.append(s)
    return kept


def _to_measurement(streams: list[Stream], family: str, n: int, cfg: IngestConfig) -> Measurement:
    data: "OrderedDict[str, np.ndarray]" = OrderedDict()
    order = [*SENSOR_CHANNELS, *RPM_CHANNELS, "force"]
    for s in streams:
        for ch, v in s.data.items():
            vv = np.zeros(n)
            vv[: min(n, len(v))] = v[:n]
            data[ch] = vv
    cols = [c for c in order if c in data]
    m = Measurement(pd.DataFrame({c: data[c] for c in cols}), cfg.target_fs, _meta([s.entry for s in streams], family, streams[0].entry.kind))
    for s in streams:
        for ch, spans in s.masked.items():
            for a, b in spans:
                _mask_within(m, ch, a, b)
    return m


def _mask_within(m: Measurement, channel: str, a: float, b: float) -> None:
    """Mask ``[a, b]`` s of ``channel`` where it overlaps the record: a stream cut to another's length
    (an IFM stream to its HBM file's) can carry a gap past the end, and a span must lie in ``[0, duration]``."""
    a, b = max(a, 0.0), min(b, m.duration)
    if b > a:
        m.flag("masked", channel, a, b)


def _add_phases(m: Measurement, cfg: IngestConfig) -> None:
    rpm_cols = [c for c in RPM_CHANNELS if c in m.data]
    if not rpm_cols or m.meta.get("kind") == "hammer":
        return
    rpm = m.data[rpm_cols].to_numpy().mean(axis=1)
    ph = segment_phases(rpm, min_rpm=cfg.phases.min_rpm, steady_tol=cfg.phases.steady_tol)
    m.meta["phases"] = {k: (None if v is None else [v[0] / m.fs, v[1] / m.fs]) for k, v in ph.as_dict().items()}
    m.meta["rpm_op"] = ph.rpm_op


# ----------------------------------------------------------------------------- main


def _read_one(e: ManifestEntry, cfg: IngestConfig) -> tuple[Stream | None, InputError | None, float]:
    """Read and condition one file; a refusal comes back as the error (picklable for pools)."""
    t0 = time.perf_counter()
    try:
        s = read_catman_stream(e, cfg) if e.format in HBM_FORMATS else read_ifm_stream(e, cfg)[0]
        return s, None, time.perf_counter() - t0
    except InputError as err:
        return None, err, time.perf_counter() - t0
    except (MemoryError, ValueError, IndexError, ZeroDivisionError, TypeError) as exc:
        # Readable but not conditionable: still a refusal, never a crash of the batch.
        what = "file too large to read into memory" if isinstance(exc, MemoryError) else f"cannot condition ({type(exc).__name__}: {exc})"
        return None, InputError(e.path, what), time.perf_counter() - t0


def ingest(
    manifest: str | os.PathLike,
    out_dir: str | os.PathLike,
    cfg: IngestConfig | Mapping[str, Any] | None = None,
    *,
    channel_maps: str | os.PathLike | Mapping[str, Any] | None = None,
) -> IngestReport:
    """Ingest every file of ``manifest`` into canonical measurements under ``out_dir``.

    Parameters
    ----------
    manifest : path-like
        YAML or CSV manifest (``pipeline/io/FORMATS.md``).
    out_dir : path-like
        Gets ``<test_id>_<family>.parquet`` per measurement, ``index.csv`` and
        ``index.parquet`` (one row per measurement), ``ingest_report.json`` and ``.md``.
    cfg : IngestConfig or mapping, optional
    channel_maps : path-like or mapping, optional
        Extra channel maps (see :func:`pipeline.io.manifest.load_manifest`).

    Returns
    -------
    IngestReport
        ``report.ok`` is False when any file or manifest row was refused (the CLI then
        exits non-zero); the other files are ingested all the same.

    Raises
    ------
    InputError
        Only when the manifest itself cannot be read.
    """
    t_start = time.perf_counter()
    cfg = cfg if isinstance(cfg, IngestConfig) else IngestConfig.from_dict(cfg)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    man = load_manifest(manifest, channel_maps=channel_maps)
    rep = IngestReport(manifest=str(manifest), out_dir=str(out))
    for err in man.errors:
        rep.refused.append(err.as_dict())
        rep.files.append({"file": str(err.path), "status": "refused", "error": str(err)})

    groups: "OrderedDict[tuple, list[Stream]]" = OrderedDict()
    workers = cfg.workers or os.cpu_count() or 1
    if workers > 1 and len(man.entries) > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=min(workers, len(man.entries))) as pool:
            results = list(pool.map(_read_one, man.entries, [cfg] * len(man.entries)))
    else:
        results = [_read_one(e, cfg) for e in man.entries]
    for e, (s, err, seconds) in zip(man.entries, results):
        if err is not None:
            rep.refused.append({**err.as_dict(), "manifest_line": e.line})
            rep.files.append({"file": e.file, "status": "refused", "error": str(err)})
            continue
        rep.files.append({"file": e.file, "status": "read", "format": e.format, "family": e.sensor_family,
                          "test_id": e.test_id, "seconds": round(seconds, 3), **{k: v for k, v in s.notes.items() if k != "gaps"},
                          "gaps": s.notes.get("gaps", [])})  # fmt: skip
        groups.setdefault(e.test_key, []).append(s)

    index_rows = []
    for key, streams in groups.items():
        hbm = [s for s in streams if s.entry.format in HBM_FORMATS]
        ifm = [s for s in streams if s.entry.format not in HBM_FORMATS]
        by_family: "OrderedDict[str, list[Stream]]" = OrderedDict()
        for s in hbm:
            by_family.setdefault(s.entry.sensor_family, []).append(s)
        n_ref = max((s.n for s in hbm), default=None)
        ref = max(hbm, key=lambda s: sum(c in SENSOR_CHANNELS for c in s.data), default=None)
        if cfg.ifm.estimate_clock and ref is not None:
            ifm = [_with_estimated_clock(s, ref, cfg) for s in ifm]
        sync_infos = {}
        for s in ifm:
            try:
                info = _sync_ifm(s, ref, cfg, n_ref)
            except InputError as err:  # pragma: no cover - defensive
                rep.refused.append(err.as_dict())
                continue
            if info["peak"] is not None and info["peak"] < cfg.sync.min_peak:
                # Without a match its samples would sit at an arbitrary lag beside the reference's.
                err = InputError(s.entry.path, f"cannot be synchronised with {info['reference']}: the streams "
                                 f"correlate at most {info['peak']:.3f}, under ingest.sync.min_peak "
                                 f"{cfg.sync.min_peak:g} (a wrong clock_hz, or another test's file?)")
                rep.refused.append({**err.as_dict(), "manifest_line": s.entry.line})
                for f in rep.files:
                    if f["file"] == s.entry.file:
                        f.update(status="refused", error=str(err))
                continue
            sync_infos[s.entry.file] = info
            by_family.setdefault(s.entry.sensor_family, []).append(s)
        # Speeds: every measurement of a test gets the rpm channels some file of it carries.
        rpm_src: dict[str, tuple[np.ndarray, list]] = {}
        for s in [*hbm, *ifm]:
            for c in RPM_CHANNELS:
                if c in s.data and c not in rpm_src:
                    rpm_src[c] = (s.data[c], s.masked.get(c, []), s.entry.file)
        for family, ss in by_family.items():
            ss = _drop_clashing(ss, family, rep)   # so each channel comes from one file (_to_measurement)
            n = max(s.n for s in ss) if n_ref is None or family not in ("IFM",) else n_ref
            try:
                m = _to_measurement(ss, family, n, cfg)
            except InputError as err:
                rep.refused.append(err.as_dict())
                continue
            for c, (v, spans, src) in rpm_src.items():
                if c not in m.data:
                    vv = np.zeros(len(m.data))
                    vv[: min(len(vv), len(v))] = v[: len(vv)]
                    m.data[c] = vv
                    m.meta.setdefault("rpm_from", {})[c] = src
                    for a, b in spans:
                        _mask_within(m, c, a, b)
            if family in cfg.saturation.families:
                for c in m.data.columns:
                    if c in SENSOR_CHANNELS:
                        for a, b in cond.detect_saturation(m.data[c].to_numpy(), m.fs, cfg.saturation):
                            m.flag("saturated", c, a, b)
            syncs = [sync_infos[s.entry.file] for s in ss if s.entry.file in sync_infos]
            if syncs:
                m.meta["sync"] = syncs
                m.meta["clock_hz"] = ss[0].notes.get("clock_hz")
                if "clock_assumed_hz" in ss[0].notes:
                    m.meta["clock_estimated_from"] = ss[0].notes["clock_from"]
            # each vendor file's start, beside meta["files"], for scoring's reference-age check
            m.meta["recorded"] = [s.recorded for s in ss]
            _add_phases(m, cfg)
            name = f"{ss[0].entry.test_id}_{family}.parquet"
            write_measurement(m, out / name)
            sat = sorted(m.quality["saturated"])
            n_masked = sum(len(v) for v in m.quality["masked"].values())
            lag = syncs[0]["lag_samples"] if syncs else None
            row = {"file": name, "test_id": ss[0].entry.test_id, "config": m.meta["config"], "condition": m.meta["condition"],
                   "kind": m.meta["kind"], "repetition": m.meta["repetition"], "sensor_family": family, "source": m.meta["source"],
                   "fs": m.fs, "n_samples": len(m.data), "duration_s": m.duration, "channels": ",".join(m.data.columns),
                   "fault_corner": m.meta.get("fault_corner"), **{f"dk_{c}": m.meta.get(f"dk_{c}") for c in ("F1R", "F1L", "F2R", "F2L")},
                   "lag_samples": lag, "n_masked_spans": n_masked, "saturated_channels": ",".join(sat),
                   "vendor_files": ";".join(m.meta["files"])}  # fmt: skip
            index_rows.append(row)
            rep.measurements.append({**row, "saturated_channels": sat, "sync": syncs,
                                     "masked": m.quality["masked"], "saturated": m.quality["saturated"]})  # fmt: skip

    index = pd.DataFrame(index_rows)
    # The measurements the last run's index lists and this run did not write again (a file now
    # refused, a row dropped) are removed: left beside the new ones they would be read as current.
    for old in sorted(_listed(out) - {str(r["file"]) for r in index_rows}):
        (out / old).unlink(missing_ok=True)
        rep.removed.append(old)
    with atomic_path(out / "index.csv") as tmp:
        index.to_csv(tmp, index=False)
    if len(index):
        with atomic_path(out / INDEX_FILE) as tmp:
            index.to_parquet(tmp, index=False)
    else:  # a run that wrote nothing must not leave the last run's index for `features` to read
        (out / INDEX_FILE).unlink(missing_ok=True)
    rep.seconds = time.perf_counter() - t_start
    write_text(out / "ingest_report.json", json.dumps(rep.to_dict(timings=False), indent=2, default=_json_default))
    write_text(out / "ingest_report.md", rep.to_markdown())
    return rep


def _listed(out: Path) -> set[str]:
    """The measurement files an ingest output folder's index lists (none without a readable one)."""
    try:
        return set(pd.read_parquet(out / INDEX_FILE, columns=["file"])["file"].astype(str))
    except (OSError, ValueError, KeyError):
        return set()


def _json_default(o: Any) -> Any:
    if isinstance(o, (np.generic,)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)
