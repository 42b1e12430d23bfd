"""IFM VSE002 / AnReSa raw CSV: read it, and write it (with the module's clock and anomalies).

The VSE002 modules flashed with AnReSa sample up to four VSA004 accelerometers and two
analogue/digital inputs (the IGW200 speed pick-ups) at a nominal 100 kHz. Appendix M of
the thesis found two faults, both reproduced by :func:`write_ifm` so that the reader's
conditioning has something real to undo:

1. the true clock is about 99 974 Hz, not 100 000 Hz;
2. at about 35 s and 53 s after the trigger the time signal is *warped* for less than a
   second (frequency and amplitude change), and the stream comes out of it having
   skipped some physical time, which is why the sync lag jumps after each event.

File layout (see ``pipeline/io/FORMATS.md``)::

    # IFM VSE002 AnReSa export
    # module: VSE_Z
    # sample_rate_hz: 100000
    # samples: 11000000
    # start: 2021-03-01T10:00:00
    # units: g;g;g;g;V
    # scale: 0.000762939453125;...;0.00244140625
    # offset: 0;0;0;0;0
    sample;ch1;ch2;ch3;ch4;din1
    0;12;-3;40;7;0
    ...

``#`` lines are ``key: value`` metadata (per-channel lists use the column separator);
the first non-``#`` line names the columns; then one row per sample. The first column is
either ``sample`` (integer index at the nominal rate) or ``time``/``time_s`` (s). Values
are either integer ADC counts (physical = offset + scale * count) or physical floats
(scale 1). Separator ``;``, ``,`` or TAB; decimal comma allowed with ``;``/TAB.
"""

from __future__ import annotations

import datetime as _dt
import io
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv

from pipeline.io.atomic import atomic_path
from pipeline.io.errors import InputError, refuse_lost_record
from pipeline.io.timestamps import wall_clock

_SEPARATORS = (";", "\t", ",")
_TIME_COLUMNS = ("sample", "time", "time_s", "t")


@dataclass(frozen=True)
class IfmAnomaly:
    """One Appendix-M event as the writer reproduces it.

    Parameters
    ----------
    t_s : float
        Start, in s after the trigger on the module's own clock.
    duration_s : float
        Length in s (thesis: under a second).
    warp : float
        Rate at which physical time runs per sample-clock second inside the span
        (1 = no warp). Signals inside look ``warp`` times faster; afterwards the stream
        has skipped ``(warp - 1) * duration_s`` s of physical time.
    gain : float
        Amplitude factor inside the span.
    """

    t_s: float
    duration_s: float
    warp: float = 1.3
    gain: float = 1.5

    @property
    def slip_s(self) -> float:
        """Physical time skipped by the stream over this event, s."""
        return (self.warp - 1.0) * self.duration_s


#: Default events at the times Appendix M reports (slips of ~4 ms and ~29 ms as in its lags).
APPENDIX_M_ANOMALIES: tuple[IfmAnomaly, ...] = (
    IfmAnomaly(35.0, 0.4, warp=1.0104, gain=1.6),
    IfmAnomaly(53.0, 0.6, warp=1.0486, gain=1.6),
)


@dataclass
class IfmFile:
    """A parsed IFM raw CSV.

    Attributes
    ----------
    path : Path
    header : dict of str to str
        The ``# key: value`` lines.
    names : list of str
        Data channel names (the time/sample column excluded).
    units : list of str
        Physical unit per channel (``""`` when not given).
    data : ndarray, shape (n_samples, n_channels), float64
        Physical values (scale and offset applied).
    sample : ndarray, shape (n_samples,), int64
        Sample index at the nominal rate (from the ``sample`` column, or time * rate).
    fs_nominal : float
        The rate the file states, Hz.
    gaps : list of (line, sample_before, sample_after)
        Missing samples (index steps above one).
    first_data_line : int
        1-based line of the first sample row.
    """

    path: Path
    header: dict[str, str]
    names: list[str]
    units: list[str]
    data: np.ndarray
    sample: np.ndarray
    fs_nominal: float
    first_data_line: int
    gaps: list[tuple[int, int, int]] = field(default_factory=list)

    @property
    def n_samples(self) -> int:
        return int(self.data.shape[0])

    def index(self, name: str) -> int:
        """Column of a channel (case-insensitive name match); KeyError when absent."""
        for i, n in enumerate(self.names):
            if n == name:
                return i
        for i, n in enumerate(self.names):
            if n.strip().lower() == name.strip().lower():
                return i
        raise KeyError(name)

    def column(self, name: str) -> np.ndarray:
        return self.data[:, self.index(name)]

    @property
    def recorded(self) -> _dt.datetime | None:
        """When the record started, from the ``# start:`` header (ISO 8601), as local wall-clock
        time like catman's (an offset is dropped); None when absent or unreadable."""
        return wall_clock(self.header.get("start"))


# ----------------------------------------------------------------------------- reading


def _locate_bad_row(path: Path, lines_iter, first_line: int, n_cols: int, sep: str, decimal: str) -> InputError:
    """Slow path, only after the fast parser failed: find the first bad row and say why."""
    for k, raw in enumerate(lines_iter):
        line = raw.rstrip("\r\n")
        lineno = first_line + k
        if not line.strip():
            return InputError(path, "blank line inside the samples", line=lineno)
        cells = line.split(sep)
        if len(cells) == n_cols + 1 and cells[-1] == "":
            cells = cells[:-1]
        if len(cells) != n_cols:
            other = [s for s in _SEPARATORS if s != sep and s in line]
            hint = f" (row looks {other[0]!r}-separated)" if len(cells) == 1 and other else ""
            return InputError(path, f"expected {n_cols} {sep!r}-separated values, found {len(cells)}{hint}", line=lineno)
        for c in cells:
            s = c.strip()
            if decimal == ",":
                s = s.replace(",", ".")
            elif "," in s:
                return InputError(path, f"value {c.strip()[:20]!r} has a decimal comma; expected '.'", line=lineno)
            try:
                v = float(s)
            except ValueError:
                what = "empty value" if not s else f"value {c.strip()[:20]!r} is not a number"
                return InputError(path, what, line=lineno)
            if not np.isfinite(v):
                return InputError(path, f"value {c.strip()[:20]!r} is not a finite number", line=lineno)
    return InputError(path, "malformed sample rows", line=first_line)


def read_ifm(
    path: str | os.PathLike,
    *,
    decimal: str | None = None,
    separator: str | None = None,
    expected_fs: float | None = None,
    fs_tolerance: float = 0.01,
) -> IfmFile:
    """Read an IFM VSE002/AnReSa raw CSV.

    Parameters
    ----------
    path : path-like
    decimal : {'.', ','}, optional
        Decimal mark; detected when None, refused when the file contradicts it.
    separator : str, optional
        Column separator; sniffed from the column-name line when None.
    expected_fs : float, optional
        Nominal rate in Hz the manifest promises (100 000 for AnReSa); refused when the
        file's differs by more than ``fs_tolerance`` (relative).

    Returns
    -------
    IfmFile

    Raises
    ------
    InputError
        Naming the file, line and problem.
    """
    path = Path(path)
    try:
        size = path.stat().st_size
        fh = open(path, "rb")
    except FileNotFoundError:
        raise InputError(path, "file does not exist") from None
    except OSError as exc:
        raise InputError(path, f"cannot read file ({exc.strerror or exc})") from None
    with fh:
        if size == 0:
            raise InputError(path, "empty file")
        try:
            return _read(path, fh, decimal, separator, expected_fs, fs_tolerance)
        except InputError:
            raise
        except (ValueError, IndexError, KeyError, OverflowError, TypeError, UnicodeDecodeError, pa.ArrowException) as exc:
            raise InputError(path, f"unreadable IFM CSV ({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''})") from None


def _read(path, fh, decimal, separator, expected_fs, fs_tolerance) -> IfmFile:
    header: dict[str, str] = {}
    header_lines = 0
    raw_header = b""
    names_line = None
    while True:
        line = fh.readline()
        if not line:
            break
        if b"\x00" in line:
            raise InputError(path, "binary content (NUL bytes); expected an IFM CSV", line=header_lines + 1)
        header_lines += 1
        raw_header += line
        text = line.decode("utf-8", errors="replace").lstrip("\ufeff").rstrip("\r\n")
        if text.startswith("#"):
            m = re.match(r"^#\s*([^:]+?)\s*:\s*(.*)$", text)
            if m:
                header[m.group(1).strip().lower()] = m.group(2).strip()
            continue
        if not text.strip():
            if names_line is None:
                continue
        names_line = text
        break
        if header_lines > 1000:  # pragma: no cover
            break
    if names_line is None or not names_line.strip():
        raise InputError(path, "no column-name line (only comments or blank lines)", line=max(header_lines, 1))
    lineno_names = header_lines

    if separator is None:
        counts = {s: names_line.count(s) for s in _SEPARATORS}
        separator = max(counts, key=counts.get)
        if counts[separator] == 0:
            raise InputError(path, "column-name line has no ';', ',' or TAB separator", line=lineno_names)
    sep = separator
    cols = [c.strip().strip('"').strip() for c in names_line.split(sep)]
    if cols and cols[-1] == "":
        cols.pop()
    if len(cols) < 2 or any(not c for c in cols):
        raise InputError(path, f"bad column-name line {names_line[:60]!r}", line=lineno_names)
    if len(set(c.lower() for c in cols)) != len(cols):
        raise InputError(path, "a column name appears twice", line=lineno_names)
    if re.match(r"^[+-]?[\d.,]+$", cols[0]):
        raise InputError(path, "first non-comment line holds numbers, not column names", line=lineno_names)
    time_col = cols[0].lower()
    names = cols[1:]
    n_ch = len(names)

    def per_channel(key: str, default: str) -> list[str]:
        if key not in header:
            return [default] * n_ch
        vals = [v.strip() for v in header[key].split(sep)]
        if len(vals) == n_ch + 1 and time_col in _TIME_COLUMNS:
            vals = vals[1:]  # tolerate a value for the time column
        if len(vals) != n_ch:
            line = 1 + raw_header.decode("utf-8", "replace").split("\n").index(next(ln for ln in raw_header.decode("utf-8", "replace").split("\n") if ln.lower().lstrip("# ").startswith(key)))
            raise InputError(path, f"header '{key}' has {len(vals)} values for {n_ch} channels", line=line)
        return vals

    units = per_channel("units", "")
    try:
        scale = np.array([float(v.replace(",", ".")) for v in per_channel("scale", "1")])
        offset = np.array([float(v.replace(",", ".")) for v in per_channel("offset", "0")])
    except ValueError:
        raise InputError(path, "header 'scale'/'offset' values are not numbers") from None
    if not np.all(np.isfinite(scale)) or not np.all(np.isfinite(offset)):
        raise InputError(path, "header 'scale'/'offset' values are not finite")

    fs_nominal = None
    for key in ("sample_rate_hz", "sample rate", "samplerate", "fs"):
        if key in header:
            try:
                fs_nominal = float(header[key].split()[0].replace(",", "."))
            except (ValueError, IndexError):
                raise InputError(path, f"header {key!r} = {header[key]!r} is not a number") from None
            if not np.isfinite(fs_nominal) or fs_nominal <= 0:
                raise InputError(path, f"header {key!r} = {header[key]!r} is not a positive rate")
            break

    first = lineno_names + 1
    body_start = fh.tell()
    peek = fh.read(1 << 16)
    fh.seek(body_start)
    if not peek.strip():
        raise InputError(path, "header but no sample rows", line=first)
    peek_txt = peek.decode("utf-8", errors="replace")
    has_comma = sep != "," and "," in peek_txt
    has_dot = "." in peek_txt
    if decimal is None:
        if has_comma and has_dot:
            raise InputError(path, "numbers mix decimal comma and decimal point", line=first)
        decimal = "," if has_comma else "."
    elif decimal == "." and has_comma:
        k = next(k for k, ln in enumerate(peek_txt.split("\n")) if "," in ln)
        raise InputError(path, "decimal comma in the samples but '.' was expected (set decimal: ',' in the manifest)", line=first + k)
    if decimal == sep:
        raise InputError(path, f"decimal mark and separator are both {sep!r}")

    col_names = [time_col] + [f"c{i}" for i in range(n_ch)]
    trailing = peek_txt.split("\n", 1)[0].rstrip("\r").endswith(sep)
    if trailing:
        col_names.append("_trailing")
    types = {c: pa.float64() for c in col_names}
    if time_col == "sample":
        types["sample"] = pa.int64()
    if trailing:
        types["_trailing"] = pa.string()
    def parse(column_types):
        fh.seek(body_start)
        return pacsv.read_csv(
            fh,
            read_options=pacsv.ReadOptions(column_names=col_names, block_size=1 << 24),
            parse_options=pacsv.ParseOptions(delimiter=sep, quote_char=False, double_quote=False),
            convert_options=pacsv.ConvertOptions(column_types=column_types, decimal_point=decimal, strings_can_be_null=False),
        )

    try:
        if "scale" in header:  # ADC counts: integer parsing is the faster path
            try:
                table = parse({**types, **{f"c{i}": pa.int32() for i in range(n_ch)}})
            except pa.ArrowInvalid:
                table = parse(types)
        else:
            table = parse(types)
    except pa.ArrowInvalid:
        fh.seek(body_start)
        txt = io.TextIOWrapper(fh, encoding="utf-8", errors="replace", newline="")
        raise _locate_bad_row(path, txt, first, n_ch + 1, sep, decimal) from None
    n = table.num_rows
    if n == 0:
        raise InputError(path, "header but no sample rows", line=first)

    data = np.empty((n, n_ch), dtype=np.float64)
    for i in range(n_ch):
        col = table.column(i + 1)
        arr = col.to_numpy(zero_copy_only=False)
        if arr.dtype.kind in "iu" and not col.null_count:
            data[:, i] = arr
            continue
        if col.null_count or not np.all(np.isfinite(arr)):
            bad = np.flatnonzero(~np.isfinite(np.asarray(arr, dtype=np.float64)))
            r = int(bad[0]) if bad.size else 0
            raise InputError(path, f"missing or non-finite value in channel {names[i]!r}", line=first + r)
        data[:, i] = arr
    data *= scale
    data += offset

    tcol = table.column(0)
    if tcol.null_count:
        r = int(np.flatnonzero(np.asarray(tcol.is_null()))[0])
        raise InputError(path, f"missing value in the {time_col!r} column", line=first + r)
    tval = tcol.to_numpy(zero_copy_only=False)
    gaps: list[tuple[int, int, int]] = []
    missing = 0  # samples absent inside the record
    if time_col == "sample":
        sample = tval.astype(np.int64)
        if fs_nominal is None:
            raise InputError(path, "a 'sample' column needs '# sample_rate_hz:' in the header")
    else:
        t = np.asarray(tval, dtype=np.float64)
        if not np.all(np.isfinite(t)):
            r = int(np.flatnonzero(~np.isfinite(t))[0])
            raise InputError(path, "non-finite time", line=first + r)
        if n >= 2 and fs_nominal is None:
            d = np.diff(t)
            pos = d[d > 0]
            if pos.size:
                fs_nominal = 1.0 / float(np.median(pos))
        if fs_nominal is None:
            raise InputError(path, "sampling rate unknown: one sample and no '# sample_rate_hz:'")
        sample = np.rint((t - t[0]) * fs_nominal).astype(np.int64)
    if n >= 2:
        d = np.diff(sample)
        dup = np.flatnonzero(d == 0)
        back = np.flatnonzero(d < 0)
        if dup.size and (not back.size or dup[0] < back[0]):
            raise InputError(path, f"duplicated {time_col} value (row repeats sample {sample[dup[0]]})", line=first + 1 + int(dup[0]))
        if back.size:
            raise InputError(path, f"{time_col} column goes backwards", line=first + 1 + int(back[0]))
        jumps = np.flatnonzero(d > 1)
        missing = int((d[jumps] - 1).sum())
        if jumps.size:
            refuse_lost_record(path, int(jumps.size), missing, n, first + 1 + int(jumps[0]),
                               f"sample {sample[jumps[0]]} -> {sample[jumps[0] + 1]}", time_col)
        for g in jumps:
            gaps.append((first + 1 + int(g), int(sample[g]), int(sample[g + 1])))
        if time_col != "sample" and n >= 3:
            step = np.median(np.diff(np.asarray(tval, dtype=np.float64)))
            if abs(1.0 / step - fs_nominal) > fs_tolerance * fs_nominal:
                raise InputError(path, f"time column steps at {1.0 / step:.6g} Hz but the header says {fs_nominal:.6g} Hz", line=first)
    if "samples" in header:
        try:
            declared = int(header["samples"].split()[0])
        except (ValueError, IndexError):
            raise InputError(path, f"header 'samples' = {header['samples']!r} is not a number") from None
        # Samples the module dropped mid-record (gaps, kept and masked) count towards the
        # declared total, as MAXLINES does for catman; only a short tail is truncation.
        if n + missing < declared:
            if time_col == "sample" and n and sample[0] > 0:  # the rows lost are the first ones, not a tail
                raise InputError(path, f"header says {declared} samples but the file holds {n}, and its sample index "
                                 f"starts at {sample[0]}, not 0: the first rows are missing", line=first)
            raise InputError(path, f"truncated: header says {declared} samples but the file holds {n}"
                             + (f" and {missing} missing in gaps" if missing else ""), line=first + n - 1)
        if n > declared:
            raise InputError(path, f"header says {declared} samples but the file holds {n}", line=first + declared)
        if n + missing > declared:
            raise InputError(path, f"header says {declared} samples but the rows and gaps span {n + missing} "
                             "(a corrupt sample index?)", line=gaps[0][0])
    if expected_fs is not None and abs(fs_nominal - expected_fs) > fs_tolerance * expected_fs:
        raise InputError(path, f"sampling rate {fs_nominal:.6g} Hz contradicts the manifest's {expected_fs:.6g} Hz", line=first)
    return IfmFile(path, header, names, units, data, sample, float(fs_nominal), first, gaps)


# ----------------------------------------------------------------------------- writing


def warped_times(n: int, true_clock_hz: float, anomalies: Sequence[IfmAnomaly] = (), t_start: float = 0.0) -> np.ndarray:
    """Physical time of each raw sample, s, shape (n,).

    Sample ``k`` is taken at clock time ``k / true_clock_hz``; inside an anomaly the
    physical time runs ``warp`` times faster, and every later sample carries the slip.
    """
    tc = np.arange(n, dtype=np.float64) / true_clock_hz
    tau = tc.copy()
    for a in sorted(anomalies, key=lambda a: a.t_s):
        inside = np.clip(tc - a.t_s, 0.0, a.duration_s)
        tau += (a.warp - 1.0) * inside
    return tau + t_start


def pulse_wave(tau: np.ndarray, edges: np.ndarray, *, duty: float = 0.1, high: float = 2.5) -> np.ndarray:
    """Inductive pick-up output at times ``tau``: high for ``duty`` of a period before each falling edge.

    Parameters
    ----------
    tau : ndarray, shape (n,)
        Sample times, s.
    edges : ndarray, shape (m,)
        Falling-edge times (weights down, thesis 3.4.1), s, increasing.
    duty : float
        Fraction of the local period the target is seen.
    high : float
        Output level when the target is seen, V.
    """
    edges = np.asarray(edges, dtype=np.float64)
    out = np.zeros(tau.shape, dtype=np.float64)
    if edges.size == 0:
        return out
    period = np.diff(edges)
    period = np.concatenate([period[:1] if period.size else [1.0], period])
    width = duty * period
    idx = np.searchsorted(edges, tau, side="left")
    ok = idx < edges.size
    idx_ok = idx[ok]
    dt_to_edge = edges[idx_ok] - tau[ok]
    out[ok] = np.where(dt_to_edge < width[idx_ok], high, 0.0)
    return out


def write_ifm(
    path: str | os.PathLike,
    channels: Mapping[str, np.ndarray],
    fs: float,
    units: Mapping[str, str] | None = None,
    *,
    duration_s: float | None = None,
    pulses: Mapping[str, np.ndarray] | None = None,
    true_clock_hz: float = 99_974.0,
    nominal_clock_hz: float = 100_000.0,
    anomalies: Sequence[IfmAnomaly] = (),
    t_start: float = 0.0,
    counts: bool = True,
    full_scale: Mapping[str, float] | None = None,
    adc_bits: int = 16,
    analog_bits: int = 12,
    separator: str = ";",
    decimal: str = ".",
    module: str = "VSE",
    time_column: str = "sample",
    pulse_duty: float = 0.1,
    pulse_high_v: float = 2.5,
    header_extra: Mapping[str, str] | None = None,
) -> Path:
    """Write what a VSE002 with AnReSa would record of the given signals.

    Parameters
    ----------
    path : path-like
        Destination ``.csv``; written atomically.
    channels : mapping of str to ndarray, each shape (m,)
        Vendor channel name -> signal in its unit (accelerations in g), sampled
        uniformly at ``fs`` on the rig's time base starting at 0 s. Sampled by linear
        interpolation, so give ``fs`` well above the content (>= 10 kHz).
    fs : float
        Rate of the given arrays, Hz.
    units : mapping of str to str, optional
        Unit per channel; default ``"g"`` for signals and ``"V"`` for pulse channels.
    duration_s : float, optional
        Clock time to record, s; default: as long as the signals last.
    pulses : mapping of str to ndarray, optional
        Pulse channels given as falling-edge times (s, rig time base); synthesised as
        the pick-up's square wave.
    true_clock_hz, nominal_clock_hz : float
        The module's real sampling clock, and the rate the file claims (Appendix M).
    anomalies : sequence of IfmAnomaly
        Warp events to reproduce (:data:`APPENDIX_M_ANOMALIES` for the thesis's).
    t_start : float
        Rig time of the first raw sample, s (the trigger offset to the HBM streams).
    counts : bool
        Write integer ADC counts with scale in the header (compact, 16-bit like the
        VSE002); else physical floats.
    full_scale : mapping of str to float, optional
        ± range per channel for quantisation (default 25 g for signals, 10 V for pulses).
    separator, decimal : str
    module : str
        Module name for the header (thesis Figure 58 names two modules, z and x).
    time_column : {'sample', 'time_s'}

    Returns
    -------
    Path
    """
    if decimal == separator:
        raise ValueError("decimal mark and separator must differ")
    sig = {k: np.asarray(v, dtype=np.float64).ravel() for k, v in channels.items()}
    pulses = {k: np.sort(np.asarray(v, dtype=np.float64).ravel()) for k, v in (pulses or {}).items()}
    lengths = {len(v) for v in sig.values()}
    if len(lengths) > 1:
        raise ValueError("all channels must have the same length")
    if duration_s is None:
        if not sig:
            raise ValueError("duration_s is needed when only pulse channels are given")
        duration_s = (lengths.pop() - 1) / fs - t_start
    n = int(np.floor(duration_s * true_clock_hz)) + 1
    tau = warped_times(n, true_clock_hz, anomalies, t_start)
    gain = np.ones(n)
    tc = np.arange(n) / true_clock_hz
    for a in anomalies:
        gain[(tc >= a.t_s) & (tc < a.t_s + a.duration_s)] *= a.gain
    units = dict(units or {})
    fsd = dict(full_scale or {})
    names, cols, unit_list, scales = [], [], [], []
    t_grid = np.arange(len(next(iter(sig.values())))) / fs if sig else None
    for name, v in sig.items():
        x = np.interp(tau, t_grid, v) * gain
        names.append(name)
        unit_list.append(units.get(name, "g"))
        cols.append(x)
        scales.append(2.0 * fsd.get(name, 25.0) / 2**adc_bits)
    for name, e in pulses.items():
        x = pulse_wave(tau, e, duty=pulse_duty, high=pulse_high_v)
        names.append(name)
        unit_list.append(units.get(name, "V"))
        cols.append(x)
        scales.append(fsd.get(name, 10.0) / 2**analog_bits)

    head = {
        "format": "IFM VSE002 AnReSa export",
        "module": module,
        "sample_rate_hz": f"{nominal_clock_hz:.10g}",
        "samples": str(n),
        "start": "2021-03-01T10:00:00",
        "units": separator.join(unit_list),
    }
    head.update(dict(header_extra or {}))
    arrays: dict[str, np.ndarray] = {}
    if time_column == "sample":
        arrays["sample"] = np.arange(n, dtype=np.int64)
    else:
        arrays[time_column] = np.arange(n) / nominal_clock_hz
    if counts:
        head["scale"] = separator.join(f"{s:.12g}" for s in scales)
        head["offset"] = separator.join("0" for _ in scales)
        for name, x, s, u in zip(names, cols, scales, unit_list):
            lim = 2 ** (adc_bits - 1) - 1
            arrays[name] = np.clip(np.rint(x / s), -lim - 1, lim).astype(np.int32)
    else:
        for name, x in zip(names, cols):
            arrays[name] = x
    table = pa.table(arrays)
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            fh.write(("".join(f"# {k}: {v}\n" for k, v in head.items())).encode())
            if counts and time_column == "sample":
                fh.write((separator.join(arrays) + "\n").encode())
                pacsv.write_csv(table, fh, pacsv.WriteOptions(include_header=False, delimiter=separator, quoting_style="none"))
            else:
                # Floats: fixed significant digits, decimal mark as asked.
                buf = io.StringIO()
                buf.write(separator.join(arrays) + "\n")
                fmt = ["%d" if k == "sample" else ("%.10g" if k == time_column else "%.7g") for k in arrays]
                np.savetxt(buf, np.column_stack([arrays[k] for k in arrays]), fmt=fmt, delimiter=separator)
                text = buf.getvalue()
                if decimal != ".":
                    head_line, rest = text.split("\n", 1)
                    text = head_line + "\n" + rest.replace(".", decimal)
                fh.write(text.encode())
    return Path(path)
