"""Batch scoring settings (``conf/score/default.yaml``) as a typed dataclass."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Mapping


@dataclass(frozen=True)
class ScoreConfig:
    """Everything ``screenwatch score`` can be told.

    Attributes
    ----------
    inputs : tuple of str
        Canonical measurements (``.parquet``), manifests (``.yaml``/``.yml``/``.csv``) of
        vendor files, or folders of canonical measurements.  Relative paths resolve
        against the repository root.
    model : str
        Registry URI (``models:/isolator-locator@hgb``), a bundle folder under
        ``models/`` or a joblib file.
    out_dir : str
        Gets ``predictions.csv``/``.parquet``, ``report.md``/``.html``, ``summary.json``
        and ``plots/``.
    max_nan_fraction : float
        A test whose share of NaN model features (counted as ``nan_count`` says) exceeds
        this is ``unscorable``.
    nan_count : {"quality", "all"}
        ``quality``: count only features lost to bad data (saturated/masked/missing
        channels, no phase); a peak that simply is not there does not count.  ``all``:
        every NaN.
    plots : bool or int
        One PNG per file (True), none (False), or only for the first N files.
    plot_signal : str
        PSD signal drawn beside the probabilities (e.g. ``pitch_R``, ``F2R_z``).
    workers : int
        Processes reading and extracting in parallel (1: this process; 0: one per CPU).
    keep_ingested : bool
        Keep the canonical measurements ingested from manifests under
        ``out_dir/ingested/`` (else a temporary folder).
    fail_on_unscorable : bool
        Count ``unscorable`` rows as failures for the exit status (``error`` rows always do).
    report : tuple of str
        ``md`` and/or ``html``.
    check_units : bool
        Refuse (``unscorable``) a test whose steady phase is no running screen in the units it
        claims: a g-force outside 1-20 g, or a vibration off the shaft speed
        (:mod:`pipeline.scoring.plausibility`); off only for a rig that is not a screen.
    reference : tuple of str
        The screen's commissioning tests (files, manifests or folders, as ``inputs``), for a
        locator read against a reference (``hgb_ref``): their feature-wise median is the
        record every input is read against, so one batch is one screen.  Ignored (with a
        warning) by a locator that reads tests alone.
    reference_max_age_days : float
        A test recorded more than this many days after its commissioning record, or more
        than a day before it, gets a quality flag: the isolators the record describes have
        aged (the reference-ageing bench: 2 % of mount drift per corner costs the reference
        its gain). Dates come from the vendor files' headers; a test or record without one
        is not checked.
    """

    inputs: tuple[str, ...] = ()
    model: str = "models:/isolator-locator@hgb"
    out_dir: str = "reports/score"
    max_nan_fraction: float = 0.5
    nan_count: str = "quality"
    plots: Any = True
    plot_signal: str = "pitch_R"
    workers: int = 1
    keep_ingested: bool = False
    fail_on_unscorable: bool = True
    report: tuple[str, ...] = ("md", "html")
    reference: tuple[str, ...] = ()
    check_units: bool = True
    reference_max_age_days: float = 365.0

    def __post_init__(self) -> None:
        if self.nan_count not in ("quality", "all"):
            raise ValueError(f"score.nan_count must be 'quality' or 'all', got {self.nan_count!r}")
        if not 0.0 <= float(self.max_nan_fraction) <= 1.0:
            raise ValueError(f"score.max_nan_fraction must lie in [0, 1], got {self.max_nan_fraction!r}")
        bad = set(self.report) - {"md", "html"}
        if bad:
            raise ValueError(f"score.report: unknown format(s) {sorted(bad)}; use md and/or html")
        if not isinstance(self.plots, (bool, int)) or (not isinstance(self.plots, bool) and self.plots < 0):
            raise ValueError(f"score.plots must be true, false or a number of files, got {self.plots!r}")
        age = self.reference_max_age_days
        if isinstance(age, bool) or not isinstance(age, (int, float)) or not age > 0:
            raise ValueError(f"score.reference_max_age_days must be a positive number of days, got {self.reference_max_age_days!r}")

    @property
    def n_plots(self) -> int | None:
        """How many files get a PNG: None = all."""
        if self.plots is True:
            return None
        if self.plots is False:
            return 0
        return int(self.plots)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any] | None) -> "ScoreConfig":
        """Build from a (partial) mapping; unknown keys are refused, not ignored."""
        d = dict(d or {})
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - names)
        if unknown:
            raise ValueError(f"unknown score config key(s) {unknown}; known: {sorted(names)}")
        for k in ("inputs", "report", "reference"):
            if isinstance(d.get(k), str):
                d[k] = [d[k]]
            if k in d:
                d[k] = tuple(str(x) for x in (d[k] or ()))
        if isinstance(d.get("plots"), str):
            v = d["plots"].strip().lower()
            d["plots"] = True if v in ("true", "all", "yes") else False if v in ("false", "none", "no") else v
            if isinstance(d["plots"], str):
                d["plots"] = _number("plots", v, int, "true, false or a number of files")
        for k, typ, what in (("max_nan_fraction", float, "a fraction in [0, 1]"),
                             ("reference_max_age_days", float, "a positive number of days"),
                             ("workers", int, "a whole number of processes (0: one per CPU)")):
            if k in d:
                d[k] = _number(k, d[k], typ, what)
        if d.get("workers", 0) < 0:
            raise ValueError(f"score.workers must be a whole number of processes (0: one per CPU), got {d['workers']!r}")
        if "model" in d:
            d["model"] = "" if d["model"] is None else str(d["model"])
        return cls(**d)

    def to_dict(self) -> dict[str, Any]:
        out = dataclasses.asdict(self)
        out["inputs"], out["report"], out["reference"] = list(self.inputs), list(self.report), list(self.reference)
        return out


def _number(key: str, value: Any, typ: type, what: str):
    if isinstance(value, bool):  # float(True) is 1.0: a YAML `yes` is no number
        raise ValueError(f"score.{key} must be {what}, got {value!r}")
    try:
        return typ(value)
    except (TypeError, ValueError):
        raise ValueError(f"score.{key} must be {what}, got {value!r}") from None
