"""Ingest settings (``conf/ingest/default.yaml``) as a typed dataclass."""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import yaml

from pipeline.config import dataclass_from_mapping

DEFAULT_CONFIG_PATH = Path(__file__).resolve().parents[2] / "conf" / "ingest" / "default.yaml"


@dataclass(frozen=True)
class LowpassConfig:
    cutoff_hz: float = 600.0  #: Butterworth cut-off, Hz
    order: int = 6  #: Butterworth order (applied twice by filtfilt)


@dataclass(frozen=True)
class IfmConfig:
    nominal_clock_hz: float = 100_000.0  #: rate AnReSa claims, Hz
    true_clock_hz: float = 99_974.0  #: Appendix M best-fit clock, Hz
    estimate_clock: bool = False  #: True: a file without clock_hz gets the clock its speed pulses imply (vs HBM)
    adc_bits: int = 16
    range_g: float = 25.0


@dataclass(frozen=True)
class AnomalyConfig:
    window_s: float = 0.25
    baseline_s: float = 4.0
    rms_ratio: float = 1.4  #: under the Appendix-M events' gain 1.6 (they read 1.59 after the anti-alias filter)
    zcr_ratio: float = 1.25
    rpm_jump: float = 0.08
    min_channel_fraction: float = 0.5
    min_rms_ms2: float = 1.0
    margin_s: float = 0.1


@dataclass(frozen=True)
class SyncConfig:
    event_window_s: float = 2.0
    max_lag_s: float = 5.0
    segment_refine_s: float = 0.1
    min_peak: float = 0.5  #: an IFM stream correlating less with the HBM one is refused, not placed at a guessed lag


@dataclass(frozen=True)
class SpeedConfig:
    pulses_per_rev: int = 1
    edge: str = "falling"
    threshold_fraction: float = 0.5
    max_period_s: float = 1.0


@dataclass(frozen=True)
class SaturationConfig:
    families: tuple[str, ...] = ("ICP",)
    range_g: float = 50.0
    clip_fraction: float = 0.98
    plateau_min_run: int = 3
    spike_k: float = 12.0
    spike_min_jump_ms2: float = 50.0
    local_window_s: float = 1.0
    recovery_s: float = 0.2
    merge_gap_s: float = 0.05


@dataclass(frozen=True)
class CatmanConfig:
    maxlines_tolerance: int = 1


@dataclass(frozen=True)
class PhaseConfig:
    min_rpm: float = 200.0
    steady_tol: float = 0.03


@dataclass(frozen=True)
class IngestConfig:
    """Everything the ingest stage can be told; defaults equal ``conf/ingest/default.yaml``.

    Frequencies in Hz, durations in s, accelerations in m/s² unless a key says ``_g``.
    """

    manifest: str = "data/raw/manifest.yaml"
    out_dir: str = "data/measurements"
    target_fs: float = 1200.0
    fs_tolerance: float = 0.01
    workers: int = 0  #: processes reading files in parallel; 0: one per CPU, 1: in this process
    lowpass: LowpassConfig = field(default_factory=LowpassConfig)
    ifm: IfmConfig = field(default_factory=IfmConfig)
    anomaly: AnomalyConfig = field(default_factory=AnomalyConfig)
    sync: SyncConfig = field(default_factory=SyncConfig)
    speed: SpeedConfig = field(default_factory=SpeedConfig)
    saturation: SaturationConfig = field(default_factory=SaturationConfig)
    catman: CatmanConfig = field(default_factory=CatmanConfig)
    phases: PhaseConfig = field(default_factory=PhaseConfig)

    def __post_init__(self) -> None:
        # a bad rate would otherwise surface as every file refused for a filter error
        if not (isinstance(self.target_fs, (int, float)) and self.target_fs > 0):
            raise ValueError(f"ingest.target_fs must be a positive sampling rate in Hz, got {self.target_fs!r}")
        if not 0 <= self.fs_tolerance < 1:
            raise ValueError(f"ingest.fs_tolerance must be a fraction in [0, 1), got {self.fs_tolerance!r}")
        if not (isinstance(self.workers, int) and self.workers >= 0):
            raise ValueError(f"ingest.workers must be a whole number of processes (0: one per CPU), got {self.workers!r}")
        # each of these would otherwise be blamed on every file (a filter error) or give inf rpm
        nyquist = self.target_fs / 2

        def whole(v):
            return isinstance(v, int) and not isinstance(v, bool) and v >= 1

        def positive(v):
            return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0

        for key, value, ok, what in (
                ("lowpass.order", self.lowpass.order, whole, "a whole Butterworth order >= 1"),
                ("lowpass.cutoff_hz", self.lowpass.cutoff_hz, lambda v: positive(v) and v <= nyquist,
                 f"a cut-off in (0, {nyquist:g}] Hz, half of ingest.target_fs"),
                ("ifm.nominal_clock_hz", self.ifm.nominal_clock_hz, positive, "a positive clock rate in Hz"),
                ("ifm.true_clock_hz", self.ifm.true_clock_hz, positive, "a positive clock rate in Hz"),
                ("speed.pulses_per_rev", self.speed.pulses_per_rev, whole, "a whole number of pulses >= 1"),
                ("speed.edge", self.speed.edge, lambda v: v in ("rising", "falling"), "'rising' or 'falling'"),
                ("speed.threshold_fraction", self.speed.threshold_fraction, lambda v: positive(v) and v < 1,
                 "a fraction in (0, 1) of the pulse channel's swing"),
                ("speed.max_period_s", self.speed.max_period_s, positive, "a positive time in s")):
            if not ok(value):
                raise ValueError(f"ingest.{key} must be {what}, got {value!r}")

    @classmethod
    def from_dict(cls, data: Mapping[str, Any] | None) -> "IngestConfig":
        """Build from a (possibly partial) mapping, e.g. a Hydra/OmegaConf node as dict.

        Raises
        ------
        ValueError
            On a key the dataclass does not know (a typo must not pass silently).
        """
        if data is not None and not isinstance(data, Mapping):
            try:  # OmegaConf DictConfig without importing omegaconf here
                from omegaconf import OmegaConf

                data = OmegaConf.to_container(data, resolve=True)
            except Exception as exc:  # pragma: no cover - only for odd inputs
                raise ValueError(f"ingest config must be a mapping, got {type(data).__name__}") from exc
        return dataclass_from_mapping(cls, data, "ingest")

    @classmethod
    def from_yaml(cls, path: str | os.PathLike = DEFAULT_CONFIG_PATH) -> "IngestConfig":
        """Read a YAML file shaped like ``conf/ingest/default.yaml``."""
        with open(path, encoding="utf-8") as fh:
            return cls.from_dict(yaml.safe_load(fh) or {})

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)
