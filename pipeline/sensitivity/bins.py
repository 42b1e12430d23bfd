"""Feature-name parser and the 23 feature bins of thesis Figure 80.

Feature columns are named ``<phase>.<signal>.<feature>`` (DESIGN.md):

* PSD features, phase ``start`` or ``stop``; signal one of the 8 sensor channels
  (``F1R_z`` …) or the 6 rigid-body motions (``pitch_L`` …); feature
  ``peak<N>.freq|mag|width|rms`` or ``psd_rms``.  Example: ``stop.pitch_R.peak2.mag``.
* Orbit features, phase ``steady``; signal a corner (``F1R`` …); feature
  ``orbit_angle|orbit_width|orbit_length``.  Example: ``steady.F2R.orbit_angle``.

Any other column (metadata, ``ema.*`` modal features, …) is not a sensitivity feature:
:func:`try_parse` returns ``None`` for it and :func:`feature_bin` returns ``None``.

The 23 bins (Figure 80)
-----------------------
Start and Stop each have 10 bins: sensor measurements × {peak frequency, peak
magnitude, peak width, peak RMS, PSD RMS} and calculated rigid-body motions × the same
five kinds.  Steady operation has 3: orbit angle, width and length.  Bin ids are
``<phase>.<source>.<kind>``, ``source`` in {``sensor``, ``rbm``, ``orbit``}, e.g.
``start.sensor.mag``, ``stop.rbm.rms_psd``, ``steady.orbit.angle`` (see :data:`BINS`).

Choices where the thesis is ambiguous (documented here, used everywhere)
-------------------------------------------------------------------------
* **Peaks.** All peaks (``peak1`` … ``peakN``) of a kind go into the same bin (Figure 80
  has no per-peak bins).  Peak numbers are assumed already aligned across runs by
  frequency band (the features stage sorts them); :mod:`pipeline.sensitivity.study`
  additionally flags peaks whose frequency moved more than a tolerance.
* **Direction.** Bins pool both directions, as Figure 80 does.  For the report tables
  (Tables 10, 11, 25, 26 give the z response; "similar results from x") each feature
  also carries a ``direction`` and a ``motion``: sensor ``*_z`` channels, ``pitch_*``
  and ``roll_*`` (differences of z channels) are ``z``; sensor ``*_x`` channels and
  ``yaw_*`` (differences of x channels) are ``x``; orbits (z–x plane) are ``zx``.
  ``motion`` is ``sensor``, ``pitch``, ``roll``, ``yaw`` or ``orbit``, giving the
  column groups of Tables 10/11 (vibration measurement, pitching, rolling motion; the
  x table has sensor and yawing motion).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Iterable

from pipeline.names import CORNERS, RBM_SIGNALS, SENSOR_CHANNELS

PSD_PHASES: tuple[str, ...] = ("start", "stop")
ORBIT_PHASE = "steady"

#: PSD feature kinds in Figure 80 order, with the label used in Tables 10/11 and units.
PSD_KINDS: tuple[str, ...] = ("freq", "mag", "width", "rms_peak", "rms_psd")
ORBIT_KINDS: tuple[str, ...] = ("angle", "width", "length")

KIND_LABELS: dict[str, str] = {
    "freq": "Freq.",
    "mag": "Mag.",
    "width": "Width",
    "rms_peak": "RMS_Peak",
    "rms_psd": "RMS_PSD",
    "angle": "Angles",
    "length": "Length",
}
#: Units of each kind as in the thesis tables (features are in the features stage's units).
KIND_UNITS: dict[str, str] = {
    "freq": "Hz",
    "mag": "unit²/Hz",
    "width": "Hz",
    "rms_peak": "unit",
    "rms_psd": "unit",
    "angle": "°",
    "length": "unit",
}

MOTION_LABELS: dict[str, str] = {
    "sensor": "Sensor vibration measurement",
    "pitch": "Calculated pitching motion",
    "roll": "Calculated rolling motion",
    "yaw": "Calculated yawing motion",
    "orbit": "Orbit",
}
#: Column groups of the PSD tables per reporting direction (Tables 10/11 for z).
DIRECTION_MOTIONS: dict[str, tuple[str, ...]] = {
    "z": ("sensor", "pitch", "roll"),
    "x": ("sensor", "yaw"),
}

_PSD_FEATURE_RE = re.compile(r"^(?:peak(?P<peak>[1-9][0-9]*)\.(?P<pk>freq|mag|width|rms)|psd_rms)$")
_ORBIT_FEATURE_RE = re.compile(r"^orbit_(?P<ok>angle|width|length)$")


def _bin_id(phase: str, source: str, kind: str) -> str:
    return f"{phase}.{source}.{kind}"


def _make_bins() -> tuple[tuple[str, str], ...]:
    out: list[tuple[str, str]] = []
    letters = "abcde"
    for phase in ("start", "steady", "stop"):
        if phase == ORBIT_PHASE:
            for i, k in enumerate(ORBIT_KINDS):
                out.append((_bin_id(phase, "orbit", k), f"Steady operation / sensor measurements / {letters[i]}. orbit {k}"))
            continue
        for source, src_label in (("sensor", "sensor measurements"), ("rbm", "calculated rigid body motion(s)")):
            for i, k in enumerate(PSD_KINDS):
                name = {"freq": "peak frequency", "mag": "peak magnitude", "width": "peak width",
                        "rms_peak": "peak RMS", "rms_psd": "PSD RMS"}[k]
                out.append((_bin_id(phase, source, k), f"{phase.capitalize()} / {src_label} / {letters[i]}. {name}"))
    return tuple(out)


#: The 23 bins of Figure 80 as (bin id, description), in the figure's order.
BINS: tuple[tuple[str, str], ...] = _make_bins()
BIN_IDS: tuple[str, ...] = tuple(b for b, _ in BINS)
assert len(BIN_IDS) == 23


@dataclass(frozen=True)
class FeatureName:
    """A parsed feature column.

    Attributes
    ----------
    column : the original column name.
    phase : ``start``, ``steady`` or ``stop``.
    signal : sensor channel, rigid-body motion or (orbits) corner.
    feature : the part after the signal, e.g. ``peak2.mag`` or ``orbit_angle``.
    kind : ``freq|mag|width|rms_peak|rms_psd`` (PSD) or ``angle|width|length`` (orbit).
    peak : peak number for peak features, else ``None``.
    source : ``sensor``, ``rbm`` or ``orbit`` (the Figure 80 split).
    motion : ``sensor``, ``pitch``, ``roll``, ``yaw`` or ``orbit`` (table column group).
    direction : ``z``, ``x`` or ``zx`` (orbits).
    corner : the corner of a sensor channel or orbit, ``None`` for rigid-body motions.
    bin : the Figure 80 bin id.
    """

    column: str
    phase: str
    signal: str
    feature: str
    kind: str
    peak: int | None
    source: str
    motion: str
    direction: str
    corner: str | None
    bin: str


def parse_feature(column: str) -> FeatureName:
    """Parse a feature column name; raise ``ValueError`` naming what is wrong.

    Examples
    --------
    >>> parse_feature("stop.pitch_R.peak2.mag").bin
    'stop.rbm.mag'
    >>> parse_feature("steady.F2R.orbit_angle").bin
    'steady.orbit.angle'
    """
    parts = str(column).split(".")
    if len(parts) < 3:
        raise ValueError(f"feature column {column!r}: expected '<phase>.<signal>.<feature>'")
    phase, signal, feature = parts[0], parts[1], ".".join(parts[2:])
    if phase in PSD_PHASES:
        m = _PSD_FEATURE_RE.match(feature)
        if not m:
            raise ValueError(f"feature column {column!r}: unknown PSD feature {feature!r} "
                             "(expected peak<N>.freq|mag|width|rms or psd_rms)")
        if m.group("peak"):
            peak = int(m.group("peak"))
            kind = {"freq": "freq", "mag": "mag", "width": "width", "rms": "rms_peak"}[m.group("pk")]
        else:
            peak, kind = None, "rms_psd"
        if signal in SENSOR_CHANNELS:
            corner, direction = signal.split("_")
            source, motion = "sensor", "sensor"
        elif signal in RBM_SIGNALS:
            motion = signal.split("_")[0]
            source, corner = "rbm", None
            direction = "x" if motion == "yaw" else "z"
        else:
            raise ValueError(f"feature column {column!r}: unknown signal {signal!r} "
                             f"(expected a sensor channel {SENSOR_CHANNELS} or a rigid-body motion "
                             f"{tuple(RBM_SIGNALS)})")
    elif phase == ORBIT_PHASE:
        m = _ORBIT_FEATURE_RE.match(feature)
        if not m:
            raise ValueError(f"feature column {column!r}: unknown steady feature {feature!r} "
                             "(expected orbit_angle|orbit_width|orbit_length)")
        if signal not in CORNERS:
            raise ValueError(f"feature column {column!r}: orbit signal must be a corner {CORNERS}")
        kind, peak, source, motion, direction, corner = m.group("ok"), None, "orbit", "orbit", "zx", signal
    else:
        raise ValueError(f"feature column {column!r}: unknown phase {phase!r} (expected start, steady, stop)")
    return FeatureName(column=str(column), phase=phase, signal=signal, feature=feature, kind=kind,
                       peak=peak, source=source, motion=motion, direction=direction, corner=corner,
                       bin=_bin_id(phase, source, kind))


def try_parse(column: str) -> FeatureName | None:
    """:func:`parse_feature`, or ``None`` for a column that is not a sensitivity feature."""
    try:
        return parse_feature(column)
    except ValueError:
        return None


def feature_bin(column: str) -> str | None:
    """The Figure 80 bin id of a feature column, ``None`` when it is not a binned feature."""
    p = try_parse(column)
    return None if p is None else p.bin


def feature_columns(columns: Iterable[str]) -> list[str]:
    """The columns, in order, that parse as binned features (everything else is metadata)."""
    return [c for c in columns if try_parse(c) is not None]


def feature_info(columns: Iterable[str]):
    """A DataFrame describing each parseable feature column (one row per column).

    Columns: ``feature, phase, signal, kind, peak, source, motion, direction, corner, bin``.
    """
    import pandas as pd

    rows = []
    for c in columns:
        p = try_parse(c)
        if p is None:
            continue
        rows.append({"feature": p.column, "phase": p.phase, "signal": p.signal, "kind": p.kind,
                     "peak": p.peak, "source": p.source, "motion": p.motion,
                     "direction": p.direction, "corner": p.corner, "bin": p.bin})
    cols = ["feature", "phase", "signal", "kind", "peak", "source", "motion", "direction", "corner", "bin"]
    return pd.DataFrame(rows, columns=cols)


def bin_parts(bin_id: str) -> tuple[str, str, str]:
    """Split a bin id into ``(phase, source, kind)``; raise ``ValueError`` if unknown."""
    if bin_id not in BIN_IDS:
        raise ValueError(f"unknown bin {bin_id!r}; expected one of {BIN_IDS}")
    phase, source, kind = bin_id.split(".")
    return phase, source, kind


def table_cells() -> list[tuple[str, str, str, str]]:
    """All report-table cells ``(phase, motion, direction, kind)`` that can hold features.

    PSD phases: z → sensor, pitch, roll; x → sensor, yaw; × the 5 PSD kinds.
    Steady: motion ``orbit``, direction ``zx`` × the 3 orbit kinds.
    """
    cells = []
    for phase in ("start", "steady", "stop"):
        if phase == ORBIT_PHASE:
            cells += [(phase, "orbit", "zx", k) for k in ORBIT_KINDS]
            continue
        for direction, motions in DIRECTION_MOTIONS.items():
            for motion in motions:
                cells += [(phase, motion, direction, k) for k in PSD_KINDS]
    return cells
