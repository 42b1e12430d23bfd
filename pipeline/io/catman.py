"""HBM catman ASCII exports (QuantumX): read them, and write files shaped like them.

The layout is that of the real catmanEasy 4.1 exports in ``tests/io/data/catman_ascii``
(see ``pipeline/io/FORMATS.md``)::

    line 1      HBM_CATMAN_DATAFILE_40
    line 2      (blank)
    line 3-4    date, time
    line 5-7    CHANNELS: n / SEPARATOR: 9 (ASCII code) / MAXLINES: m (padded)
    line 8      (blank)
    line 9      channel names            (n cells, no trailing separator)
    line 10     units                    (n cells; an empty cell is an empty unit)
    line 11-37  27 per-channel metadata rows (T0, dt, amplifier, filter, sensor, ...)
    line 38     (blank)
    line 39-    samples, one row per time step, every row ends with the separator

Real exports write ``MAXLINES`` one more than the rows they hold; the reader accepts that.
Variations accepted: ';' or ',' separator (from ``SEPARATOR`` or sniffed), decimal comma,
CRLF line ends, extra or fewer metadata rows, no signature block, no trailing separator.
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
import pandas as pd

from pipeline.io.atomic import atomic_path
from pipeline.io.errors import InputError, refuse_lost_record

SIGNATURE = "HBM_CATMAN_DATAFILE_40"
_SEPARATORS = ("\t", ";", ",")
_MAX_HEADER_LINES = 500

#: Per-channel metadata rows of a catmanEasy 4.1 export, in file order.
META_ROWS: tuple[str, ...] = (
    "datetime", "blank", "T0", "dt", "ch", "serial", "amplifier", "amplifier_id",
    "transducer", "linearization", "electrical_unit", "engineering_unit", "nominal",
    "nominal_id", "scaling", "scaling_id", "filter", "fg", "zero", "tare",
    "software_zero", "gage_factor", "bridge_factor", "software_scaling", "sensor",
    "sensor_tid", "cable",
)  # fmt: skip

# Recognised by content when the row count differs from the 4.1 layout.
_META_PREFIXES = {
    "T0": "T0 =", "dt": "dt =", "filter": "Filter =", "fg": "fg =", "sensor_tid": "Sensor T-ID:",
    "sensor": "Sensor:", "gage_factor": "Gage factor", "bridge_factor": "Bridge factor",
    "software_scaling": "Software scaling", "scaling": "Scaling =", "cable": "Cable length",
    "serial": "Serial No.",
}  # fmt: skip

_NUM = re.compile(r"^[+-]?(\d+([.,]\d*)?|[.,]\d+)([eE][+-]?\d+)?$")


@dataclass
class CatmanChannel:
    """One column of a catman export.

    Attributes
    ----------
    name : str
        The name cell as written, e.g. ``"Force_south CH=3"``.
    unit : str
        The unit cell, e.g. ``"kN"``; ``""`` when the export has none.
    meta : dict of str to str
        Per-channel metadata cells keyed by :data:`META_ROWS` names (or by the prefixes
        in ``_META_PREFIXES`` when the export has another row count), raw text.
    """

    name: str
    unit: str
    meta: dict[str, str] = field(default_factory=dict)

    @property
    def short_name(self) -> str:
        """Name without the ``" CH=n"`` suffix catman appends."""
        return re.sub(r"\s+CH=\d+\s*$", "", self.name).strip()

    @property
    def dt_s(self) -> float | None:
        """Sampling interval from the ``dt =500 ms`` row, in s; None when absent."""
        return _parse_dt(self.meta.get("dt", ""))

    @property
    def is_time(self) -> bool:
        return self.name.strip().lower().startswith("time")


@dataclass
class CatmanFile:
    """A parsed catman export.

    Attributes
    ----------
    path : Path
    header : dict of str to str
        Global header lines: ``signature``, ``date``, ``time`` and the ``KEY: value`` lines
        (``CHANNELS``, ``SEPARATOR``, ``MAXLINES``) as text.
    channels : list of CatmanChannel
        Every column, time columns included, in file order.
    data : ndarray, shape (n_samples, n_channels), float64
        The samples, column ``j`` belonging to ``channels[j]``.
    separator, decimal : str
        What the file used.
    first_data_line : int
        1-based line number of the first sample row.
    """

    path: Path
    header: dict[str, str]
    channels: list[CatmanChannel]
    data: np.ndarray
    separator: str
    decimal: str
    first_data_line: int
    #: Dropped samples: ``(line, t_before, t_after)`` for each step of two or more dt.
    gaps: list[tuple[int, float, float]] = field(default_factory=list)
    _dt: float | None = None
    #: 1-based line of the channel names.
    names_line: int | None = None

    @property
    def names(self) -> list[str]:
        return [c.name for c in self.channels]

    @property
    def recorded(self) -> _dt.datetime | None:
        """When the export was started, from the header's date and time lines (``18.12.2019``,
        ``18:10``); None when either is absent or not a real date."""
        d, t = self.header.get("date"), self.header.get("time")
        if not d or not t:
            return None
        for fmt in ("%d.%m.%Y %H:%M:%S", "%d.%m.%Y %H:%M", "%d.%m.%y %H:%M:%S", "%d.%m.%y %H:%M"):
            try:
                return _dt.datetime.strptime(f"{d} {t}", fmt)
            except ValueError:
                continue
        return None

    @property
    def n_samples(self) -> int:
        return int(self.data.shape[0])

    def index(self, name: str) -> int:
        """Column of a channel, matched on its full name or its name without ``CH=n``.

        Raises
        ------
        KeyError
            If no channel matches.
        InputError
            If the name without ``CH=n`` fits several channels (the same sensor exported
            twice): picking one would be a guess.
        """
        for i, c in enumerate(self.channels):
            if name == c.name:
                return i
        key = name.strip().lower()
        for match in (lambda c: name == c.short_name,
                      lambda c: key in (c.name.strip().lower(), c.short_name.lower())):
            hits = [i for i, c in enumerate(self.channels) if match(c)]
            if len(hits) > 1:
                raise InputError(self.path, f"channel {name!r} fits {len(hits)} columns "
                                 f"({', '.join(repr(self.channels[i].name) for i in hits)}); "
                                 "name it in full, with its CH=n", line=self.names_line)
            if hits:
                return hits[0]
        raise KeyError(name)

    def column(self, name: str) -> np.ndarray:
        """Samples of one channel, shape (n_samples,)."""
        return self.data[:, self.index(name)]

    @property
    def time_index(self) -> int | None:
        for i, c in enumerate(self.channels):
            if c.is_time:
                return i
        return None

    @property
    def time(self) -> np.ndarray:
        """Time in s from the time column, or from ``dt`` when there is none."""
        i = self.time_index
        if i is not None:
            return self.data[:, i]
        return np.arange(self.n_samples) * (self.dt or 1.0)

    @property
    def dt(self) -> float | None:
        """Sampling interval in s: from the time column when present, else the header."""
        if self._dt:
            return self._dt
        for c in self.channels:
            if c.dt_s:
                return c.dt_s
        return None

    @property
    def fs(self) -> float | None:
        """Sampling rate in Hz (1/dt)."""
        dt = self.dt
        return None if not dt else 1.0 / dt


# ----------------------------------------------------------------------------- reading


def _parse_dt(cell: str) -> float | None:
    m = re.match(r"\s*dt\s*=\s*([0-9.,eE+-]+)\s*(ms|s|us|µs|min)?", cell or "")
    if not m:
        return None
    try:
        value = float(m.group(1).replace(",", "."))
    except ValueError:
        return None
    scale = {"ms": 1e-3, "s": 1.0, "us": 1e-6, "µs": 1e-6, "min": 60.0, None: 1e-3}[m.group(2)]
    return value * scale if value > 0 else None


def _decode(raw: bytes) -> str:
    if raw.startswith(b"\xef\xbb\xbf"):
        raw = raw[3:]
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        # catman on Windows writes cp1252 ('m/s²' as 0xB2); latin-1 never fails.
        return raw.decode("latin-1")


def _split(line: str, sep: str) -> list[str]:
    return line.split(sep)


def _is_number(cell: str) -> bool:
    return bool(_NUM.match(cell.strip()))


def read_catman(
    path: str | os.PathLike,
    *,
    decimal: str | None = None,
    separator: str | None = None,
    expected_fs: float | None = None,
    fs_tolerance: float = 0.01,
    maxlines_tolerance: int = 1,
) -> CatmanFile:
    """Read a catman ASCII export.

    Parameters
    ----------
    path : path-like
        The ``.txt`` export.
    decimal : {'.', ','}, optional
        Decimal mark; detected when None. A file whose numbers contradict a given mark
        is refused.
    separator : str, optional
        Column separator; taken from ``SEPARATOR:`` or sniffed when None. A file whose
        rows contradict it is refused.
    expected_fs : float, optional
        Sampling rate in Hz the manifest promises; refused when the file's differs by
        more than ``fs_tolerance`` (relative).
    maxlines_tolerance : int
        How many rows fewer than ``MAXLINES`` are accepted (real exports: one).

    Returns
    -------
    CatmanFile

    Raises
    ------
    InputError
        For anything that makes the file unusable, naming the line.
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputError(path, "file does not exist") from None
    except OSError as exc:
        raise InputError(path, f"cannot read file ({exc.strerror or exc})") from None
    if not raw.strip():
        raise InputError(path, "empty file")
    if b"\x00" in raw[:4096]:
        raise InputError(path, "binary content (NUL bytes); expected a catman ASCII export", line=1)
    text = _decode(raw).replace("\r\n", "\n").replace("\r", "\n")
    lines = text.split("\n")
    try:
        return _parse(path, lines, decimal, separator, expected_fs, fs_tolerance, maxlines_tolerance)
    except InputError:
        raise
    except (ValueError, IndexError, KeyError, OverflowError, TypeError) as exc:  # pragma: no cover - safety net
        raise InputError(path, f"unreadable catman export ({type(exc).__name__}: {exc})") from None


def _parse(path, lines, decimal, separator, expected_fs, fs_tolerance, maxlines_tolerance) -> CatmanFile:
    header: dict[str, str] = {}
    i = 0
    n_lines = len(lines)
    has_signature = lines[0].strip().startswith("HBM_CATMAN_DATAFILE")
    if has_signature:
        header["signature"] = lines[0].strip()
        i = 1
        while i < min(n_lines, 40):
            s = lines[i].strip()
            m = re.match(r"^([A-Z][A-Z_ ]*):\s*(.*)$", s)
            if m:
                header[m.group(1).strip()] = m.group(2).strip()
            elif re.match(r"^\d{1,2}\.\d{1,2}\.\d{2,4}$", s):
                header["date"] = s
            elif re.match(r"^\d{1,2}:\d{2}(:\d{2})?$", s):
                header["time"] = s
            elif s:
                break
            i += 1
    else:
        while i < n_lines and not lines[i].strip():
            i += 1
    if i >= n_lines or not lines[i].strip():
        raise InputError(path, "no channel-name line after the header", line=min(i + 1, n_lines))
    names_line = i

    if separator is None and "SEPARATOR" in header:
        try:
            separator = chr(int(header["SEPARATOR"]))
        except (ValueError, OverflowError):
            raise InputError(path, f"SEPARATOR {header['SEPARATOR']!r} is not an ASCII code", line=6) from None
    if separator is None:
        counts = {s: lines[names_line].count(s) for s in _SEPARATORS}
        separator = max(counts, key=counts.get)
        if counts[separator] == 0:
            separator = "\t"  # a single-channel file: any separator will do
    sep = separator

    names = _split(lines[names_line], sep)
    while len(names) > 1 and not names[-1].strip():
        names.pop()
    names = [n.strip() for n in names]
    n_ch = len(names)
    if "CHANNELS" in header:
        try:
            declared = int(header["CHANNELS"])
        except ValueError:
            raise InputError(path, f"CHANNELS {header['CHANNELS']!r} is not a number", line=5) from None
        if declared != n_ch:
            hint = ""
            if n_ch == 1:
                other = [s for s in _SEPARATORS if s != sep and lines[names_line].count(s) >= declared - 1]
                if other:
                    hint = f" (the line looks {other[0]!r}-separated, header says {sep!r})"
            raise InputError(path, f"header says CHANNELS: {declared} but the name line has {n_ch} {sep!r}-separated names{hint}", line=names_line + 1)
    if any(not n for n in names):
        raise InputError(path, "empty channel name", line=names_line + 1)
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        raise InputError(path, f"channel name {dup!r} appears twice", line=names_line + 1)

    # Units: the next line unless it already holds samples.
    j = names_line + 1
    units = [""] * n_ch
    if j < n_lines and lines[j].strip() and not _is_number(_split(lines[j], sep)[0]):
        cells = _split(lines[j], sep)
        if len(cells) > n_ch and any(c.strip() for c in cells[n_ch:]):
            raise InputError(path, f"unit line has {len(cells)} cells for {n_ch} channels", line=j + 1)
        units = [(cells[k].strip() if k < len(cells) else "") for k in range(n_ch)]
        j += 1

    # Metadata rows until a truly empty line (the 4.1 layout) or the first sample row.
    meta_rows: list[list[str]] = []
    while True:
        if j >= n_lines:
            raise InputError(path, "no sample rows after the header", line=n_lines)
        if j - names_line > _MAX_HEADER_LINES:
            raise InputError(path, f"no sample rows within {_MAX_HEADER_LINES} lines of the channel names", line=j + 1)
        line = lines[j]
        if line == "" or line.strip() == "" and sep not in line:
            j += 1
            while j < n_lines and lines[j].strip() == "" and sep not in lines[j]:
                j += 1
            break
        cells = _split(line, sep)
        if cells and _is_number(cells[0]) and sum(_is_number(c) for c in cells) >= max(1, n_ch - 1):
            break
        meta_rows.append(cells)
        j += 1
    first = j
    channel_meta: list[dict[str, str]] = [{} for _ in range(n_ch)]
    for r, cells in enumerate(meta_rows):
        for k in range(n_ch):
            cell = cells[k] if k < len(cells) else ""
            if len(meta_rows) == len(META_ROWS):
                key = META_ROWS[r]
            else:
                key = next((name for name, pre in _META_PREFIXES.items() if cell.strip().startswith(pre)), f"row{r + 1}")
            channel_meta[k].setdefault(key, cell)
    channels = [CatmanChannel(names[k], units[k], channel_meta[k]) for k in range(n_ch)]

    # Samples.
    body = lines[first:]
    while body and body[-1].strip() == "":
        body.pop()
    if not body:
        raise InputError(path, "header but no sample rows", line=first + 1)
    blank = next((k for k, ln in enumerate(body) if not ln.strip()), None)
    if blank is not None:
        raise InputError(path, "blank line inside the samples", line=first + 1 + blank)
    counts = np.fromiter((ln.count(sep) for ln in body), dtype=np.int64, count=len(body))
    trailing = body[0].endswith(sep) and counts[0] == n_ch
    want = n_ch if trailing else n_ch - 1
    bad = np.flatnonzero(counts != want)
    if bad.size:
        k = int(bad[0])
        cells = body[k].split(sep)
        got = len(cells) - (1 if body[k].endswith(sep) else 0)
        problem = f"expected {n_ch} {sep!r}-separated values, found {got}"
        other = [s for s in _SEPARATORS if s != sep and s in body[k]]
        if got <= 1 and other:
            problem += f" (row looks {other[0]!r}-separated; header/manifest says {sep!r})"
        elif k == len(body) - 1:
            problem += " (file truncated?)"
        raise InputError(path, problem, line=first + 1 + k)

    sample = body[: min(len(body), 200)]
    has_comma = sep != "," and any("," in ln for ln in sample)
    has_dot = any("." in ln for ln in sample)
    if decimal is None:
        if has_comma and has_dot:
            k = next(k for k, ln in enumerate(sample) if "," in ln)
            raise InputError(path, "numbers mix decimal comma and decimal point", line=first + 1 + k)
        decimal = "," if has_comma else "."
    elif decimal == "." and has_comma:
        k = next(k for k, ln in enumerate(sample) if "," in ln)
        raise InputError(path, "decimal comma in the samples but '.' was expected (set decimal: ',' in the manifest)", line=first + 1 + k)
    elif decimal == "," and has_dot and not has_comma:
        k = next(k for k, ln in enumerate(sample) if "." in ln)
        raise InputError(path, "decimal point in the samples but ',' was expected", line=first + 1 + k)
    if decimal == sep:
        raise InputError(path, f"decimal mark and separator are both {sep!r}")

    block = "\n".join(body)
    try:
        frame = pd.read_csv(
            io.StringIO(block), sep=sep, header=None, decimal=decimal, engine="c",
            usecols=range(n_ch), dtype=str, keep_default_na=False, na_filter=False,
        )  # fmt: skip
    except (pd.errors.ParserError, ValueError) as exc:
        m = re.search(r"line (\d+)", str(exc))
        line = first + int(m.group(1)) if m else first + 1
        raise InputError(path, f"malformed sample rows ({str(exc).splitlines()[0]})", line=line) from None
    data = np.empty((len(frame), n_ch), dtype=np.float64)
    for k in range(n_ch):
        col = frame.iloc[:, k]
        if decimal == ",":
            col = col.str.replace(",", ".", regex=False)
        num = pd.to_numeric(col.str.strip(), errors="coerce").to_numpy(dtype=np.float64)
        bad_rows = np.flatnonzero(~np.isfinite(num))
        if bad_rows.size:
            r = int(bad_rows[0])
            cell = frame.iat[r, k]
            what = "empty value" if not cell.strip() else f"value {cell.strip()[:20]!r} is not a finite number"
            raise InputError(path, f"{what} in channel {names[k]!r}", line=first + 1 + r)
        data[:, k] = num

    n = data.shape[0]
    cf = CatmanFile(path, header, channels, data, sep, decimal, first + 1, names_line=names_line + 1)
    ti = cf.time_index
    if ti is not None and n >= 2:
        t = data[:, ti]
        d = np.diff(t)
        back = np.flatnonzero(d < 0)
        dup = np.flatnonzero(d == 0)
        if dup.size and (not back.size or dup[0] < back[0]):
            raise InputError(path, f"duplicated time {t[dup[0] + 1]:g} s", line=first + 2 + int(dup[0]))
        if back.size:
            raise InputError(path, f"time column goes backwards ({t[back[0]]:g} s -> {t[back[0] + 1]:g} s)", line=first + 2 + int(back[0]))
        dt = float(np.median(d))
        ratio = d / dt
        steps = np.rint(ratio)
        odd = np.flatnonzero((np.abs(ratio - steps) > 0.25) | (steps < 1))
        if odd.size:
            raise InputError(path, f"irregular sampling: step {d[odd[0]]:g} s where the usual step is {dt:g} s", line=first + 2 + int(odd[0]))
        # Whole missing samples happen in real exports (a DAQ dropout): keep, report.
        for g in np.flatnonzero(steps >= 2):
            cf.gaps.append((first + 2 + int(g), float(t[g]), float(t[g + 1])))
        cf._dt = dt
        hdr_dt = channels[ti].dt_s
        if hdr_dt and abs(hdr_dt - dt) > fs_tolerance * dt:
            raise InputError(path, f"time column steps {dt:g} s but its header says dt = {hdr_dt:g} s", line=first)
    # Rows dropped by the DAQ count towards MAXLINES (the real cycle00 export: one).
    missing = int(sum(round((b - a) / cf._dt) - 1 for _, a, b in cf.gaps)) if cf.gaps else 0
    if cf.gaps:  # the real export's dropout is one row
        line, a, b = cf.gaps[0]
        refuse_lost_record(path, len(cf.gaps), missing, n, line, f"{a:g} s -> {b:g} s", "time")
    if "MAXLINES" in header:
        try:
            maxlines = int(header["MAXLINES"].split()[0])
        except (ValueError, IndexError):
            raise InputError(path, f"MAXLINES {header['MAXLINES']!r} is not a number", line=7) from None
        if n + missing < maxlines - maxlines_tolerance:
            raise InputError(path, f"truncated: header says MAXLINES {maxlines} but the file holds {n} sample rows", line=first + n)
        if n > maxlines:
            raise InputError(path, f"header says MAXLINES {maxlines} but the file holds {n} sample rows", line=first + maxlines + 1)

    fs = cf.fs
    if expected_fs is not None:
        if fs is None:
            raise InputError(path, "no time column and no dt in the header: sampling rate unknown")
        if abs(fs - expected_fs) > fs_tolerance * expected_fs:
            raise InputError(path, f"sampling rate {fs:.6g} Hz contradicts the manifest's {expected_fs:.6g} Hz", line=first)
    return cf


# ----------------------------------------------------------------------------- writing


def _fmt_number(x: float) -> str:
    return f"{x:.10g}"


def _default_meta(unit: str, k: int, dt_ms: float, when: _dt.datetime, t0: _dt.datetime) -> dict[str, str]:
    return {
        "datetime": when.strftime("%d.%m.%Y-%H:%M"),
        "blank": "",
        "T0": "T0 =" + t0.strftime("%y.%m.%d %H:%M:%S"),
        "dt": f"dt ={dt_ms:.10g} ms",
        "ch": f"CH {k}",
        "serial": "Serial No. (Electronics / CP)Not available",
        "amplifier": "Not available ID=0",
        "amplifier_id": "Not available ID=0",
        "transducer": "Not available ID=0",
        "linearization": "x1=0 y1=0;x2=0 y2=0",
        "electrical_unit": f"{'V':<9}(Electr.)",
        "engineering_unit": f"{unit:<9}(Engin.)",
        "nominal": "0  Nominal value",
        "nominal_id": "Not available ID=0",
        "scaling": "Scaling = Engineering units ID=0",
        "scaling_id": "Not available ID=0",
        "filter": "Filter = Not available ID=0",
        "fg": "fg = Not available ID=0",
        "zero": "0  Zero",
        "tare": "0  Tare",
        "software_zero": "0  Software-Zero",
        "gage_factor": "Gage factor = 0",
        "bridge_factor": "Bridge factor = 0",
        "software_scaling": "Software scaling: None",
        "sensor": "Sensor: None",
        "sensor_tid": "Sensor T-ID: None",
        "cable": "Cable length correction Not available",
    }


def write_catman(
    path: str | os.PathLike,
    channels: Mapping[str, Sequence[float] | np.ndarray],
    fs: float,
    units: Mapping[str, str] | None = None,
    *,
    header_extra: Mapping[str, str] | None = None,
    channel_meta: Mapping[str, Mapping[str, str]] | None = None,
    decimal: str = ".",
    separator: str = "\t",
    digits: int = 6,
    time_channel: str | None = "Time  1 - default sample rate",
    start: _dt.datetime | None = None,
    number_channels: bool = True,
    line_end: str = "\n",
    maxlines_off_by_one: bool = True,
) -> Path:
    """Write a catman ASCII export shaped like the real catmanEasy 4.1 files.

    Parameters
    ----------
    path : path-like
        Destination ``.txt``; written atomically.
    channels : mapping of str to array, each shape (n,)
        Vendor channel name -> samples in that channel's unit. Names are written as
        ``"<name> CH=<k>"`` when ``number_channels`` (catman's habit).
    fs : float
        Sampling rate in Hz; the time column runs ``0, 1/fs, ...``.
    units : mapping of str to str, optional
        Unit text per channel (``"m/s²"`` is written as ``"m/s^2"`` to stay ASCII).
    header_extra : mapping, optional
        Overrides of the global lines: ``date``, ``time``.
    channel_meta : mapping of str to mapping, optional
        Per-channel overrides of the metadata cells keyed by :data:`META_ROWS` names,
        e.g. ``{"F1R_z": {"sensor": "Sensor: PCB 13329"}}``.
    decimal : {'.', ','}
    separator : str
        ``"\\t"`` (catman's default), ``";"`` or ``","``.
    digits : int
        Significant digits of the samples (real exports: about 4).
    time_channel : str or None
        Name of the leading time column; None leaves it out (dt stays in the header).
    maxlines_off_by_one : bool
        Write ``MAXLINES`` as rows + 1 like the real exports.

    Returns
    -------
    Path
    """
    if decimal == separator:
        raise ValueError("decimal mark and separator must differ")
    names = list(channels)
    cols = [np.asarray(channels[n], dtype=np.float64).ravel() for n in names]
    n = len(cols[0]) if cols else 0
    if any(len(c) != n for c in cols):
        raise ValueError("all channels must have the same length")
    units = dict(units or {})
    extra = dict(header_extra or {})
    cmeta = {k: dict(v) for k, v in (channel_meta or {}).items()}
    start = start or _dt.datetime(2021, 3, 1, 10, 0, 0)
    dt_ms = 1000.0 / fs

    all_names, all_units, all_cols, all_meta = [], [], [], []
    k0 = 1
    if time_channel is not None:
        all_names.append(f"{time_channel} CH=1" if number_channels else time_channel)
        all_units.append("s")
        all_cols.append(np.arange(n) / fs)
        all_meta.append(_default_meta("", 0, dt_ms, start, start))
        k0 = 2
    for k, (name, col) in enumerate(zip(names, cols)):
        unit = units.get(name, "").replace("²", "^2")
        all_names.append(f"{name} CH={k + k0}" if number_channels else name)
        all_units.append(unit)
        all_cols.append(col)
        meta = _default_meta(unit, k, dt_ms, start, start)
        meta.update(cmeta.get(name, {}))
        all_meta.append(meta)

    nch = len(all_names)
    rows = n + 1 if maxlines_off_by_one else n
    head = [
        SIGNATURE,
        "",
        extra.get("date", start.strftime("%d.%m.%Y")),
        extra.get("time", start.strftime("%H:%M")),
        f"CHANNELS: {nch}",
        f"SEPARATOR: {ord(separator)}",
        "MAXLINES: " + f"{rows:<19}",
        "",
        separator.join(all_names),
        separator.join(all_units),
    ]
    for key in META_ROWS:
        head.append(separator.join(m[key] for m in all_meta))
    head.append("")

    fmt = [("%.10g" if (time_channel is not None and j == 0) else f"%.{int(digits)}g") for j in range(nch)]
    arr = np.column_stack(all_cols) if all_cols else np.zeros((n, 0))
    buf = io.StringIO()
    # Every sample row ends with the separator, as in the real exports.
    np.savetxt(buf, arr, fmt=fmt, delimiter=separator, newline=separator + "\n")
    body = buf.getvalue()
    if decimal != ".":
        body = body.replace(".", decimal)
    text = "\n".join(head) + "\n" + body
    if line_end != "\n":
        text = text.replace("\n", line_end)
    with atomic_path(path) as tmp:
        tmp.write_bytes(text.encode("latin-1", errors="replace"))
    return Path(path)
