"""Every number of the feature recipe (thesis Section 3.9), in one dataclass tree.

Defaults are the thesis's values; ``conf/features/default.yaml`` mirrors them and
:meth:`FeatureConfig.from_dict` reads that file's content (or a Hydra node turned into a
plain dict) back, rejecting unknown keys so a typo never silently falls back to a default.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Mapping

from pipeline.config import dataclass_from_mapping
from pipeline.names import MIN_PSD_RPM


@dataclass(frozen=True)
class WelchConfig:
    """Welch PSD recipe (thesis 3.9.4 step 3)."""

    window: str = "hann"
    nperseg: int = 2048  #: block size, samples (≈1.7 s at 1200 Hz)
    overlap: float = 0.75  #: fraction of a block shared with the next one
    nfft: int = 8192  #: zero-padded FFT length (≈0.15 Hz resolution at 1200 Hz)
    scaling: str = "density"
    #: Decimate by this factor before Welch, with nperseg/noverlap/nfft scaled alike
    #: (same block duration, overlap and 0.146 Hz grid); 1 = literal full-rate recipe.
    #: Keeps the features inside their time budget; the 1.5-20 Hz PSD differs < 0.5 %.
    decimate: int = 8

    @property
    def noverlap(self) -> int:
        return int(self.nperseg * self.overlap)


@dataclass(frozen=True)
class PeakConfig:
    """PSD peak features (thesis 3.9.2 and 3.9.4 step 5)."""

    n_peaks: int = 3  #: peaks kept per PSD
    search_band: tuple[float, float] = (1.5, 20.0)  #: Hz, where peaks are looked for
    rms_band: tuple[float, float] = (1.5, 20.0)  #: Hz, band of the PSD RMS
    width_ratio: float = 0.7071067811865476  #: width measured at peak * this (1/√2)
    min_rel_prominence: float = 0.01  #: peaks below this fraction of the PSD max are ignored
    n_candidates: int = 8  #: peaks kept before band assignment picks ``n_peaks``


@dataclass(frozen=True)
class OdsConfig:
    """Operating deflection shapes by FDD (:mod:`pipeline.features.ods`).  Window, overlap
    and nfft are the PSD's (``welch``), peak widths and prominence too (``peaks``)."""

    #: False leaves the ``<phase>.ods.*`` columns out (the thesis's feature set alone)
    enabled: bool = True
    #: ``coast`` (below ``min_rpm`` after the stop phase, to the record's end), ``start``, ``stop``
    phases: tuple[str, ...] = ("coast",)
    n_peaks: int = 3  #: peaks of the first singular value kept per phase, each with its shape
    nperseg: int = 4096  #: block, samples (3.4 s at 1200 Hz: the coast modes lie at 0.6-4 Hz)
    search_band: tuple[float, float] = (0.5, 4.0)  #: Hz, where its peaks are looked for
    #: the coast's rate is cut by this before the spectra (1200 -> 37.5 Hz): its modes lie below
    #: 4 Hz, and the PSD's 8 would leave 4x the spectrum to decompose.  Block length and grid stay
    decimate: int = 32

    def __post_init__(self) -> None:
        bad = [p for p in self.phases if p not in ("coast", "start", "stop")]
        if bad:
            raise ValueError(f"features.ods.phases: unknown phase(s) {bad} (expected coast, start, stop)")
        if self.decimate < 1 or self.nperseg % self.decimate:
            raise ValueError(f"features.ods.decimate={self.decimate} must be a positive divisor of "
                             f"features.ods.nperseg={self.nperseg}")


@dataclass(frozen=True)
class BandConfig:
    """Peak band fitting on a baseline set (:mod:`pipeline.features.bands`)."""

    min_gap: float = 0.75  #: Hz; baseline peak frequencies further apart start a new band
    min_support: float = 0.3  #: fraction of baseline runs a band must be seen in
    baseline_query: str = "fault_corner == 'none'"  #: rows of a table that are baseline


@dataclass(frozen=True)
class OrbitConfig:
    """Steady-state orbit features (thesis 3.9.3 and 3.9.4 stationary stream)."""

    band: tuple[float, float] = (12.0, 20.0)  #: Hz, band kept by the FFT integration
    trim_s: float = 0.5  #: s cut from both ends after integration (edge leakage)
    method: str = "polar"  #: "polar" (thesis choice, Eq. 33-34) or "ellipse" (Eq. 6-8)
    peak_distance: float = 0.3  #: min spacing of radius extrema, fraction of a revolution


@dataclass(frozen=True)
class EMAConfig:
    """Experimental modal analysis (thesis 3.9.1)."""

    record_s: float | None = None  #: s per impact record; None = whole record is one impact
    window_final: float = 0.001  #: exponential window value at the record end
    pretrigger_s: float = 0.01  #: s kept before each detected impact
    impact_threshold: float = 0.1  #: fraction of the max force that marks an impact
    rbm_range: tuple[float, float] = (1.0, 25.0)  #: Hz, fit range of rigid-body modes
    flex_range: tuple[float, float] = (25.0, 100.0)  #: Hz, fit range of flexible modes
    max_order: int = 27  #: highest model order of the stabilisation diagram
    method: str = "lscf"  #: "lscf" or "lsce" (sdypy-EMA)
    tol_freq: float = 0.01  #: relative frequency change counted as stable
    tol_damping: float = 0.05  #: relative damping change counted as stable
    min_stable: int = 5  #: orders a pole must stay stable over to be picked
    max_damping: float = 0.3  #: poles with more damping are discarded as computational
    n_rbm_modes: int = 4  #: ``ema.rbmN`` feature slots
    n_flex_modes: int = 0  #: ``ema.flexN`` feature slots


@dataclass(frozen=True)
class FeatureConfig:
    """The whole feature recipe.

    Attributes
    ----------
    fs : float
        Expected sampling rate, Hz; a measurement at another rate is refused.
    min_rpm, steady_tol : float
        Phase segmentation (:func:`pipeline.io.phases.segment_phases`).
    psd_phases : tuple of str
        Phases whose PSD features are taken.
    align : str
        Peak slotting when no bands are given: ``"frequency"`` orders the kept peaks
        by frequency, ``"magnitude"`` by height.
    """

    fs: float = 1200.0
    min_rpm: float = MIN_PSD_RPM
    steady_tol: float = 0.03
    psd_phases: tuple[str, ...] = ("start", "stop")
    align: str = "frequency"
    welch: WelchConfig = field(default_factory=WelchConfig)
    peaks: PeakConfig = field(default_factory=PeakConfig)
    ods: OdsConfig = field(default_factory=OdsConfig)
    bands: BandConfig = field(default_factory=BandConfig)
    orbit: OrbitConfig = field(default_factory=OrbitConfig)
    ema: EMAConfig = field(default_factory=EMAConfig)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any] | None) -> "FeatureConfig":
        """Build from a nested mapping (YAML / Hydra content); missing keys keep defaults."""
        return dataclass_from_mapping(cls, d, "features")

    def to_dict(self) -> dict[str, Any]:
        """Nested plain dict (tuples as lists), the shape of ``conf/features/default.yaml``."""
        return _to_plain(dataclasses.asdict(self))


def _to_plain(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _to_plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_to_plain(v) for v in obj]
    return obj
