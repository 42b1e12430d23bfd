"""The ingest manifest: which vendor file is which test (YAML or CSV).

One row per vendor file. See ``pipeline/io/FORMATS.md`` for the full description; in
short a YAML manifest is::

    defaults: {source: rig, screen: test_screen}
    channel_maps:
      ICP:
        "ICP F1R z": {channel: F1R_z, unit: g}
        "ICP F1R x": {channel: F1R_x, unit: g, sign: -1}   # faces -x (thesis 3.4.1)
    files:
      - file: c1/cold_r1_icp.txt
        format: catman
        kind: operational
        config: 1
        condition: cold
        repetition: 1
        sensor_family: ICP
        fs: 1200
        channel_map: ICP
        temperatures: {F1R: 11.2, F1L: 10.9, F2R: 10.9, F2L: 11.7}
        static_compression_mm: {F1R: 43, F1L: 55, F2R: 66, F2L: 65}

and a CSV manifest has the same keys as columns (``temp_F1R``, ``comp_F1R_mm``,
``dk_F1R`` ... for the per-corner values) with the channel maps in a YAML file.
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import yaml

from pipeline.io.errors import InputError
from pipeline.names import (CORNERS, FAULT_CLASSES, FORCE_CHANNEL, ISOLATOR_KINDS, RPM_CHANNELS, SENSOR_CHANNELS,
                           SENSOR_FAMILIES, SOURCES)

FORMATS = ("catman", "ifm")
KINDS = ("operational", "hammer")
CONDITIONS = ("cold", "hot")
CANONICAL_CHANNELS: tuple[str, ...] = SENSOR_CHANNELS + RPM_CHANNELS + (FORCE_CHANNEL,)

#: Units accepted per channel kind, with the factor to SI (m/s², rpm, N).
ACCEL_UNITS = {"g": 9.80665, "mg": 9.80665e-3, "m/s²": 1.0, "m/s^2": 1.0, "m/s2": 1.0, "ms-2": 1.0, "m/s**2": 1.0, "m s-2": 1.0}
SPEED_UNITS = {"rpm": 1.0, "1/min": 1.0, "rev/min": 1.0, "hz": 60.0, "rev/s": 60.0}
PULSE_UNITS = ("pulse", "v", "mv", "counts", "ttl", "")
FORCE_UNITS = {"n": 1.0, "kn": 1000.0, "lbf": 4.4482216152605}

_KNOWN_KEYS = {
    "file", "format", "kind", "config", "condition", "repetition", "sensor_family", "fs",
    "channel_map", "channels", "temperatures", "static_compression_mm", "static_compression_m",
    "fault_corner", "dk", "source", "screen", "isolators", "clock_hz", "decimal", "separator",
    "module", "test", "motor_temperatures", "weight_setting",
}  # fmt: skip


def channel_kind(channel: str) -> str:
    """``accel``, ``speed`` or ``force`` for a canonical channel name."""
    if channel in SENSOR_CHANNELS:
        return "accel"
    if channel in RPM_CHANNELS:
        return "speed"
    if channel == FORCE_CHANNEL:
        return "force"
    raise ValueError(f"unknown canonical channel {channel!r}; expected one of {CANONICAL_CHANNELS}")


def normalise_unit(unit: str | None) -> str | None:
    """Lower-case, ASCII-friendly unit text (``m/s²`` -> ``m/s^2``); None stays None."""
    if unit is None:
        return None
    return str(unit).strip().replace("\u00b2", "^2").replace("sec", "s").lower()


def unit_factor(unit: str | None, kind: str) -> float | None:
    """Factor taking ``unit`` to SI for a channel of ``kind``; None if pulses; KeyError if unknown."""
    u = normalise_unit(unit) or ""
    if kind == "accel":
        table = {normalise_unit(k): v for k, v in ACCEL_UNITS.items()}
        if u in table:
            return table[u]
    elif kind == "speed":
        if u in SPEED_UNITS:
            return SPEED_UNITS[u]
        if u in PULSE_UNITS:
            return None  # a pulse train, converted by edges
    elif kind == "force":
        if u in FORCE_UNITS:
            return FORCE_UNITS[u]
    raise KeyError(unit)


@dataclass(frozen=True)
class ChannelSpec:
    """How one vendor channel becomes a canonical one.

    Attributes
    ----------
    vendor : str
        Name in the file (catman: with or without the ``CH=n`` suffix).
    channel : str
        Canonical name (:data:`CANONICAL_CHANNELS`).
    unit : str or None
        Unit of the values in the file; None: take the file's own unit cell.
    sign : float
        +1, or -1 for a sensor facing the negative model axis.
    """

    vendor: str
    channel: str
    unit: str | None = None
    sign: float = 1.0

    @property
    def kind(self) -> str:
        return channel_kind(self.channel)


@dataclass(frozen=True)
class ManifestEntry:
    """One manifest row: a vendor file and what it is.

    Attributes
    ----------
    path : Path
        Absolute path of the vendor file.
    file : str
        The path as written in the manifest (relative to it).
    line : int
        Line of the row in the manifest (for error messages).
    format, kind, condition, sensor_family : str
    config, repetition : int
    fs : float
        Expected sampling rate, Hz (nominal 100 000 for IFM).
    channels : tuple of ChannelSpec
    temperatures : dict of str to float
        Isolator temperature per corner, °C.
    static_compression_m : dict of str to float
        Static compression per corner, m.
    fault_corner : str or None
    dk : dict of str to float
        True relative stiffness change per corner (``dk_F1R`` ...), where known.
    clock_hz : float or None
        True sampling clock of an IFM module, Hz, when known for this file.
    """

    path: Path
    file: str
    line: int
    format: str
    kind: str
    config: int
    condition: str
    repetition: int
    sensor_family: str
    fs: float
    channels: tuple[ChannelSpec, ...]
    source: str = "rig"
    screen: str | None = None
    isolators: dict[str, str] = field(default_factory=dict)
    temperatures: dict[str, float] = field(default_factory=dict)
    motor_temperatures: dict[str, float] = field(default_factory=dict)
    weight_setting: float | None = None
    static_compression_m: dict[str, float] = field(default_factory=dict)
    fault_corner: str | None = None
    dk: dict[str, float] = field(default_factory=dict)
    clock_hz: float | None = None
    decimal: str | None = None
    separator: str | None = None
    module: str | None = None

    @property
    def test_key(self) -> tuple[int, str, str, int]:
        """``(config, condition, kind, repetition)``: files of one test share it."""
        return (self.config, self.condition, self.kind, self.repetition)

    @property
    def test_id(self) -> str:
        """E.g. ``c1_cold_operational_r1``."""
        return f"c{self.config}_{self.condition}_{self.kind}_r{self.repetition}"


@dataclass
class Manifest:
    """Loaded manifest: the good rows and the refusals of bad ones."""

    path: Path
    entries: list[ManifestEntry]
    errors: list[InputError]


def _parse_channel_map(mp: Any, where: Path, line: int, name: str = "inline") -> tuple[ChannelSpec, ...]:
    if not isinstance(mp, Mapping) or not mp:
        raise InputError(where, f"channel map {name!r} must be a non-empty mapping vendor name -> channel", line=line)
    specs = []
    seen: set[str] = set()
    for vendor, spec in mp.items():
        if isinstance(spec, str):
            spec = {"channel": spec}
        if not isinstance(spec, Mapping) or "channel" not in spec:
            raise InputError(where, f"channel map {name!r}: entry {vendor!r} needs 'channel'", line=line)
        ch = str(spec["channel"])
        if ch not in CANONICAL_CHANNELS:
            raise InputError(where, f"channel map {name!r}: {vendor!r} -> unknown channel {ch!r}; expected one of {', '.join(CANONICAL_CHANNELS)}", line=line)
        if ch in seen:
            raise InputError(where, f"channel map {name!r}: channel {ch!r} mapped twice", line=line)
        seen.add(ch)
        unit = spec.get("unit")
        unit = None if unit is None or (isinstance(unit, float) and math.isnan(unit)) else str(unit)
        try:
            sign = float(spec.get("sign", 1))
        except (TypeError, ValueError):
            raise InputError(where, f"channel map {name!r}: sign of {vendor!r} must be +1 or -1", line=line) from None
        if sign not in (1.0, -1.0):
            raise InputError(where, f"channel map {name!r}: sign of {vendor!r} must be +1 or -1, got {sign:g}", line=line)
        if unit is not None:
            try:
                unit_factor(unit, channel_kind(ch))
            except KeyError:
                raise InputError(where, f"channel map {name!r}: unit {unit!r} of {vendor!r} does not fit a {channel_kind(ch)} channel", line=line) from None
        specs.append(ChannelSpec(str(vendor), ch, unit, sign))
    return tuple(specs)


#: What a row may say before it is a unit slip, not a screen (kelvin, metres given as mm, a
#: percentage given as a fraction).  The campaign's rows (Table 6): isolators at 10-39 °C compressed 10-77 mm.
TEMP_C = (-40.0, 90.0)
MOTOR_TEMP_C = (-40.0, 150.0)
COMPRESSION_MM = (0.5, 300.0)
DK_RANGE = (-1.0, 3.0)


def _numbers(value: Mapping, where: Path, line: int, what: str) -> dict[str, float]:
    out = {}
    for k, v in value.items():
        try:
            out[str(k)] = float(v)
        except (TypeError, ValueError):
            raise InputError(where, f"{what}[{k}] = {v!r} is not a number", line=line) from None
    return out


def _in_range(values: dict[str, float], lo: float, hi: float, unit: str, what: str, where: Path,
              line: int) -> dict[str, float]:
    for k, v in values.items():
        if not lo <= v <= hi:
            hint = {" °C": " (kelvin?)" if v > 200 else "", " mm": " (metres?)" if v < lo else "",
                    " m": " (millimetres?)" if v > hi else ""}[unit]
            raise InputError(where, f"{what}[{k}] = {v:g}{unit} is outside {lo:g} to {hi:g}{unit}{hint}", line=line)
    return values


def _corner_dict(value: Any, where: Path, line: int, what: str) -> dict[str, float]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise InputError(where, f"{what} must map corners {CORNERS} to numbers", line=line)
    out = {}
    for k, v in value.items():
        if k not in CORNERS:
            raise InputError(where, f"{what}: unknown corner {k!r}; expected {CORNERS}", line=line)
        if v is None or (isinstance(v, str) and not v.strip()):
            continue
        try:
            out[k] = float(v)
        except (TypeError, ValueError):
            raise InputError(where, f"{what}[{k}] = {v!r} is not a number", line=line) from None
        if not math.isfinite(out[k]):
            raise InputError(where, f"{what}[{k}] is not finite", line=line)
    return out


def _entry(row: Mapping[str, Any], base: Path, where: Path, line: int, maps: Mapping[str, Any], check_exists: bool) -> ManifestEntry:
    unknown = sorted(str(k) for k in set(row) - _KNOWN_KEYS)
    if unknown:
        raise InputError(where, f"unknown key(s) {unknown}", line=line)

    def need(key: str) -> Any:
        v = row.get(key)
        if v is None or (isinstance(v, str) and not v.strip()):
            raise InputError(where, f"missing '{key}'", line=line)
        return v

    rel = str(need("file")).strip()
    fmt = str(need("format")).strip().lower()
    if fmt not in FORMATS:
        raise InputError(where, f"format {fmt!r} unknown; expected one of {FORMATS}", line=line)
    kind = str(row.get("kind") or "operational").strip().lower()
    if kind not in KINDS:
        raise InputError(where, f"kind {kind!r} unknown; expected one of {KINDS}", line=line)
    cond = str(need("condition")).strip().lower()
    if cond not in CONDITIONS:
        raise InputError(where, f"condition {cond!r} unknown; expected one of {CONDITIONS}", line=line)
    fam = str(need("sensor_family")).strip()
    fam = next((f for f in SENSOR_FAMILIES if f.lower() == fam.lower()), fam)
    if fam not in SENSOR_FAMILIES:
        raise InputError(where, f"sensor_family {fam!r} unknown; expected one of {SENSOR_FAMILIES}", line=line)
    ints = {}
    for key in ("config", "repetition"):
        v = need(key)
        try:
            f = float(v)
            if f != int(f):
                raise ValueError
            ints[key] = int(f)
        except (TypeError, ValueError, OverflowError):
            raise InputError(where, f"{key} = {v!r} is not an integer", line=line) from None
    if not 1 <= ints["config"] <= 99:
        raise InputError(where, f"config {ints['config']} out of range", line=line)
    try:
        fs = float(need("fs"))
    except (TypeError, ValueError):
        raise InputError(where, f"fs = {row.get('fs')!r} is not a number", line=line) from None
    if not math.isfinite(fs) or fs <= 0:
        raise InputError(where, f"fs = {row.get('fs')!r} must be a positive rate in Hz", line=line)
    clock = row.get("clock_hz")
    if clock is not None and not (isinstance(clock, str) and not clock.strip()):
        try:
            clock = float(clock)
        except (TypeError, ValueError):
            raise InputError(where, f"clock_hz = {clock!r} is not a number", line=line) from None
        if not math.isfinite(clock) or clock <= 0:
            raise InputError(where, "clock_hz must be a positive rate in Hz", line=line)
    else:
        clock = None

    cmap = row.get("channels", row.get("channel_map"))
    if cmap is None:
        raise InputError(where, "missing 'channel_map' (a name under channel_maps, or an inline mapping)", line=line)
    if isinstance(cmap, str):
        name = cmap.strip()
        if name not in maps:
            raise InputError(where, f"channel map {name!r} not defined (known: {sorted(maps)})", line=line)
        specs = _parse_channel_map(maps[name], where, line, name)
    else:
        specs = _parse_channel_map(cmap, where, line)

    temps = _in_range(_corner_dict(row.get("temperatures"), where, line, "temperatures"), *TEMP_C, " °C",
                      "temperatures", where, line)
    mtemps = row.get("motor_temperatures") or {}
    if not isinstance(mtemps, Mapping):
        raise InputError(where, "motor_temperatures must map L/R to °C", line=line)
    mtemps = _in_range(_numbers(mtemps, where, line, "motor_temperatures"), *MOTOR_TEMP_C, " °C",
                       "motor_temperatures", where, line)
    if row.get("static_compression_m") is not None:
        comp = _in_range(_corner_dict(row.get("static_compression_m"), where, line, "static_compression_m"),
                         COMPRESSION_MM[0] / 1000, COMPRESSION_MM[1] / 1000, " m", "static_compression_m", where, line)
    else:
        comp_mm = _in_range(_corner_dict(row.get("static_compression_mm"), where, line, "static_compression_mm"),
                            *COMPRESSION_MM, " mm", "static_compression_mm", where, line)
        comp = {k: v / 1000.0 for k, v in comp_mm.items()}
    dk = _corner_dict(row.get("dk"), where, line, "dk")
    for k, v in dk.items():
        if not DK_RANGE[0] < v <= DK_RANGE[1]:
            raise InputError(where, f"dk[{k}] = {v:g} is not a relative stiffness change in ({DK_RANGE[0]:g}, "
                                    f"{DK_RANGE[1]:g}]" + (" (a percentage? -0.2 is 20 % softer)" if abs(v) >= 1 else ""),
                             line=line)
    weight = _weight_setting(row.get("weight_setting"), where, line)
    fault = row.get("fault_corner")
    if fault is not None and not (isinstance(fault, str) and not fault.strip()):
        fault = str(fault).strip()
        if fault not in FAULT_CLASSES:
            raise InputError(where, f"fault_corner {fault!r} unknown; expected one of {FAULT_CLASSES}", line=line)
    else:
        fault = None
    source = str(row.get("source") or "rig").strip()
    if source not in SOURCES:
        raise InputError(where, f"source {source!r} unknown; expected one of {SOURCES}", line=line)
    dec = row.get("decimal")
    dec = None if dec in (None, "", "auto") else str(dec)
    if dec not in (None, ".", ","):
        raise InputError(where, f"decimal {dec!r} must be '.' or ','", line=line)
    sep = row.get("separator")
    sep = {"tab": "\t", "\\t": "\t", "semicolon": ";", "comma": ","}.get(str(sep).lower(), sep) if sep not in (None, "", "auto") else None
    if sep is not None and sep not in ("\t", ";", ","):
        raise InputError(where, f"separator {sep!r} must be tab, ';' or ','", line=line)

    path = (base / rel).resolve() if not Path(rel).is_absolute() else Path(rel)
    if check_exists and not path.is_file():
        what = "is a folder, not a vendor file" if path.is_dir() else "does not exist"
        raise InputError(where, f"file {rel!r} {what} (looked for {path})", line=line)
    isolators = row.get("isolators") or {}
    if not isinstance(isolators, Mapping):
        raise InputError(where, "isolators must map corners to isolator names", line=line)
    for k, v in isolators.items():
        if str(v).split("_")[0] not in ISOLATOR_KINDS:
            raise InputError(where, f"isolators[{k}] = {v!r} is no isolator of a known kind ({', '.join(ISOLATOR_KINDS)}, "
                                    "e.g. coil_d20, resatec_old)", line=line)
    return ManifestEntry(
        path=path, file=rel, line=line, format=fmt, kind=kind, config=ints["config"], condition=cond,
        repetition=ints["repetition"], sensor_family=fam, fs=fs, channels=specs, source=source,
        screen=None if row.get("screen") is None else str(row.get("screen")), isolators=dict(isolators),
        temperatures=temps, motor_temperatures=mtemps,
        weight_setting=weight, static_compression_m=comp, fault_corner=fault, dk=dk, clock_hz=clock, decimal=dec, separator=sep,
        module=None if row.get("module") is None else str(row.get("module")),
    )  # fmt: skip


def _weight_setting(v: Any, where: Path, line: int | None) -> float | None:
    """The exciter weight setting as a fraction of the full eccentric moment (test card)."""
    if v is None or (isinstance(v, str) and not v.strip()):
        return None
    try:
        w = float(v)
    except (TypeError, ValueError):
        raise InputError(where, f"weight_setting = {v!r} is not a number", line=line) from None
    if not math.isfinite(w) or w <= 0:
        raise InputError(where, f"weight_setting = {v!r} must be a positive fraction of the full eccentric "
                                "moment", line=line)
    if w > 1.0:
        hint = f"; {w:g} looks like a percentage: write {w / 100:g}" if 1.0 < w <= 100.0 else ""
        raise InputError(where, f"weight_setting = {v!r} must be a fraction in (0, 1]{hint}", line=line)
    return w


def _yaml_rows(text: str, where: Path) -> tuple[dict, list[tuple[int, Any]]]:
    try:
        doc = yaml.safe_load(text)
        node = yaml.compose(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        raise InputError(where, f"not valid YAML ({getattr(exc, 'problem', None) or exc})", line=None if mark is None else mark.line + 1) from None
    if isinstance(doc, list):
        doc = {"files": doc}
    if not isinstance(doc, Mapping) or "files" not in doc:
        raise InputError(where, "a YAML manifest needs a 'files' list (and optionally 'defaults', 'channel_maps')", line=1)
    files = doc["files"]
    if not isinstance(files, list):
        raise InputError(where, "'files' must be a list of rows", line=1)
    lines = [1] * len(files)
    if isinstance(node, yaml.MappingNode):
        for k, v in node.value:
            if k.value == "files" and isinstance(v, yaml.SequenceNode):
                lines = [item.start_mark.line + 1 for item in v.value]
    elif isinstance(node, yaml.SequenceNode):
        lines = [item.start_mark.line + 1 for item in node.value]
    return doc, list(zip(lines, files))


def _csv_rows(text: str, where: Path) -> list[tuple[int, dict]]:
    sample = text[:4096]
    delim = ";" if sample.count(";") > sample.count(",") else ("\t" if sample.count("\t") > sample.count(",") else ",")
    reader = csv.DictReader(io.StringIO(text), delimiter=delim)
    if not reader.fieldnames or "file" not in [f.strip() for f in reader.fieldnames]:
        raise InputError(where, "a CSV manifest needs a header row with at least a 'file' column", line=1)
    rows = []
    for rec in reader:
        line = reader.line_num
        rec = {(k or "").strip(): (v.strip() if isinstance(v, str) else v) for k, v in rec.items()}
        if None in rec or "" in rec and rec[""]:
            rows.append((line, {"__error__": "more cells than header columns"}))
            continue
        rec.pop("", None)
        row: dict[str, Any] = {}
        temps, comp_mm, comp_m, dk, mtemps = {}, {}, {}, {}, {}
        for k, v in rec.items():
            if v is None or v == "":
                continue
            if k.startswith("temp_") and k[5:] in CORNERS:
                temps[k[5:]] = v
            elif k.startswith("comp_") and k.endswith("_mm"):
                comp_mm[k[5:-3]] = v
            elif k.startswith("comp_") and k.endswith("_m"):
                comp_m[k[5:-2]] = v
            elif k.startswith("dk_"):
                dk[k[3:]] = v
            elif k.startswith("motor_temp_"):
                mtemps[k[11:]] = v
            else:
                row[k] = v
        if temps:
            row["temperatures"] = temps
        if comp_mm:
            row["static_compression_mm"] = comp_mm
        if comp_m:
            row["static_compression_m"] = comp_m
        if dk:
            row["dk"] = dk
        if mtemps:
            row["motor_temperatures"] = mtemps
        rows.append((line, row))
    return rows


def load_manifest(
    path: str | os.PathLike,
    *,
    channel_maps: str | os.PathLike | Mapping[str, Any] | None = None,
    check_exists: bool = True,
) -> Manifest:
    """Load and validate a manifest.

    Parameters
    ----------
    path : path-like
        ``.yaml``/``.yml`` or ``.csv``. Files are resolved relative to its folder.
    channel_maps : path-like or mapping, optional
        Channel maps by name (merged over the manifest's own ``channel_maps``). For a CSV
        manifest the default is ``channel_maps.yaml`` beside it.
    check_exists : bool
        Refuse rows whose file does not exist.

    Returns
    -------
    Manifest
        Good rows in ``entries``; a bad row becomes an :class:`InputError` in
        ``errors`` naming the manifest line, and the others still load.

    Raises
    ------
    InputError
        When the manifest itself cannot be read (missing, empty, not YAML/CSV).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputError(path, "manifest does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(path, f"cannot read manifest ({exc})") from None
    if not text.strip():
        raise InputError(path, "empty manifest")
    base = path.parent.resolve()
    maps: dict[str, Any] = {}
    defaults: dict[str, Any] = {}
    if path.suffix.lower() == ".csv":
        rows = _csv_rows(text, path)
        if channel_maps is None and (base / "channel_maps.yaml").is_file():
            channel_maps = base / "channel_maps.yaml"
    else:
        doc, rows = _yaml_rows(text, path)
        cm, df = doc.get("channel_maps") or {}, doc.get("defaults") or {}
        if not isinstance(cm, Mapping) or not isinstance(df, Mapping):
            raise InputError(path, "'channel_maps' and 'defaults' must be mappings")
        maps.update({str(k): v for k, v in cm.items()})
        defaults = dict(df)
    if channel_maps is not None:
        if isinstance(channel_maps, Mapping):
            maps.update(channel_maps)
        else:
            cm_path = Path(channel_maps)
            try:
                loaded = yaml.safe_load(cm_path.read_text(encoding="utf-8"))
            except FileNotFoundError:
                raise InputError(cm_path, "channel-map file does not exist") from None
            except (OSError, yaml.YAMLError) as exc:
                raise InputError(cm_path, f"cannot read channel maps ({exc})") from None
            if not isinstance(loaded, Mapping) or not isinstance(loaded.get("channel_maps", loaded), Mapping):
                raise InputError(cm_path, "channel-map file must map names to channel maps")
            maps.update({str(k): v for k, v in loaded.get("channel_maps", loaded).items()})
    entries: list[ManifestEntry] = []
    errors: list[InputError] = []
    seen: dict[Path, int] = {}
    for line, row in rows:
        try:
            if not isinstance(row, Mapping):
                raise InputError(path, "row must be a mapping of keys to values", line=line)
            if "__error__" in row:
                raise InputError(path, row["__error__"], line=line)
            e = _entry({**defaults, **row}, base, path, line, maps, check_exists)
            if e.path in seen:
                raise InputError(path, f"file {e.file!r} already listed on line {seen[e.path]}", line=line)
            seen[e.path] = line
            entries.append(e)
        except InputError as exc:
            errors.append(exc)
        except (TypeError, ValueError, AttributeError, KeyError, OverflowError) as exc:
            errors.append(InputError(path, f"bad row ({type(exc).__name__}: {exc})", line=line))
    return Manifest(path, entries, errors)
