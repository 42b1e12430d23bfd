"""The canonical measurement: one test as a table of channels plus metadata.

Everything downstream of the readers reads only this (DESIGN.md, "Canonical measurement").
On disk it is a Parquet file with float32 columns and the metadata as JSON under the
``screenwatch`` key of the file's key-value metadata.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from pipeline.io.atomic import atomic_path

META_KEY = b"screenwatch"
FORMAT_VERSION = 1


@dataclass
class Measurement:
    """One test: channels sampled at ``fs`` and what is known about them.

    Parameters
    ----------
    data : pandas.DataFrame
        One column per channel (names from :mod:`pipeline.names`), one row per sample.
        Accelerations in m/s², displacements in m, velocities in m/s, speed in rpm,
        force in N.
    fs : float
        Sampling rate in Hz.
    meta : dict
        Source (``simulated``/``rig``/``real``), screen, isolators per corner,
        configuration, condition, repetition, sensor family, temperatures (°C), static
        compressions (m), labels (``fault_corner``, ``dk_*``) where known, and
        ``quality``: ``{"saturated": {channel: [[t0, t1], ...]}, "masked": {...}}``
        with spans in seconds.
    """

    data: pd.DataFrame
    fs: float
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not np.isfinite(self.fs) or self.fs <= 0:
            raise ValueError(f"sampling rate fs must be positive, got {self.fs!r}")

    @property
    def t(self) -> np.ndarray:
        """Sample times in s, starting at 0."""
        return np.arange(len(self.data)) / self.fs

    @property
    def duration(self) -> float:
        """Length of the record in s."""
        return len(self.data) / self.fs

    @property
    def quality(self) -> dict[str, dict[str, list[list[float]]]]:
        """Quality flags: ``{"saturated": {...}, "masked": {...}}`` spans per channel."""
        q = self.meta.setdefault("quality", {})
        q.setdefault("saturated", {})
        q.setdefault("masked", {})
        return q

    def flag(self, kind: str, channel: str, t0: float, t1: float) -> None:
        """Record a span ``[t0, t1]`` s of ``channel`` as ``saturated`` or ``masked``."""
        if kind not in ("saturated", "masked"):
            raise ValueError(f"flag kind must be 'saturated' or 'masked', got {kind!r}")
        self.quality[kind].setdefault(channel, []).append([float(t0), float(t1)])

    def bad_mask(self, channel: str) -> np.ndarray:
        """Boolean array, True where ``channel`` lies in a saturated or masked span."""
        bad = np.zeros(len(self.data), dtype=bool)
        t = self.t
        for kind in ("saturated", "masked"):
            for t0, t1 in self.quality[kind].get(channel, []):
                bad |= (t >= t0) & (t <= t1)
        return bad


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    return obj


def write_measurement(m: Measurement, path: str | os.PathLike) -> Path:
    """Write ``m`` as canonical Parquet (float32 columns), atomically.

    Returns the path written.
    """
    table = pa.Table.from_pandas(m.data.astype(np.float32), preserve_index=False)
    meta = {"format_version": FORMAT_VERSION, "fs": float(m.fs), **_jsonable(m.meta)}
    existing = table.schema.metadata or {}
    table = table.replace_schema_metadata({**existing, META_KEY: json.dumps(meta).encode()})
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp, compression="zstd")
    return Path(path)


def read_measurement(path: str | os.PathLike) -> Measurement:
    """Read a canonical measurement written by :func:`write_measurement`.

    Raises
    ------
    ValueError
        If the file is not a screenwatch measurement, naming the file and the key at
        fault: no metadata, another ``format_version``, an ``fs`` that is not a positive
        number, malformed ``quality`` spans, no rows, or a channel column that is not
        numeric.
    """
    path = Path(path)
    try:
        table = pq.read_table(path)
    except (OSError, pa.ArrowInvalid) as exc:
        raise ValueError(f"{path}: not a readable Parquet file ({exc})") from exc
    raw = (table.schema.metadata or {}).get(META_KEY)
    if raw is None:
        raise ValueError(f"{path}: Parquet file has no screenwatch metadata; not a canonical measurement")
    try:
        meta = json.loads(raw)
    except ValueError as exc:
        raise ValueError(f"{path}: screenwatch metadata is not valid JSON ({exc})") from exc
    if not isinstance(meta, dict):
        raise ValueError(f"{path}: screenwatch metadata must be a JSON object, got {type(meta).__name__}")
    version = meta.pop("format_version", None)
    if version is not None and (isinstance(version, bool) or version != FORMAT_VERSION):
        raise ValueError(f"{path}: metadata 'format_version' = {version!r}; this screenwatch reads "
                         f"version {FORMAT_VERSION} (written by a different release?)")
    fs = meta.pop("fs", None)
    if fs is None:
        raise ValueError(f"{path}: measurement metadata has no sampling rate 'fs'")
    if not _finite(fs) or fs <= 0:
        raise ValueError(f"{path}: metadata 'fs' = {fs!r:.40} is not a positive sampling rate in Hz (a bare number)")
    _check_quality(path, meta.get("quality", {}))
    if table.num_rows == 0:
        raise ValueError(f"{path}: measurement holds no samples (0 rows)")
    bad = [f"{f.name!r} ({f.type})" for f in table.schema
           if not (pa.types.is_floating(f.type) or pa.types.is_integer(f.type))]
    if bad:
        raise ValueError(f"{path}: channel column {bad[0]} is not numeric; channels hold numbers in SI units")
    data = table.to_pandas()
    return Measurement(data=data, fs=float(fs), meta=meta)


def _finite(v: Any) -> bool:
    """A JSON number that is a finite float: not a bool, a string, or an integer beyond float range."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return False
    try:
        return bool(np.isfinite(float(v)))
    except OverflowError:
        return False


def _check_quality(path: Path, quality: Any) -> None:
    """Refuse a ``quality`` entry that is not ``{kind: {channel: [[t0, t1], ...]}}``, naming the key."""
    if not isinstance(quality, dict) or not all(isinstance(quality.get(k, {}), dict) for k in ("saturated", "masked")):
        raise ValueError(f"{path}: metadata 'quality' must map 'saturated' and 'masked' to channel spans, "
                         f"got {quality!r:.80}")
    for kind in ("saturated", "masked"):
        for channel, spans in quality.get(kind, {}).items():
            ok = isinstance(spans, list) and all(
                isinstance(s, (list, tuple)) and len(s) == 2
                and all(_finite(v) for v in s)
                and s[0] <= s[1]
                for s in spans)
            if not ok:
                raise ValueError(f"{path}: metadata 'quality.{kind}.{channel}' must be a list of [t0, t1] spans "
                                 f"in s with t0 <= t1, got {spans!r:.80}")
