"""Features: PSD peaks, rigid-body motions, orbits and EMA (thesis Section 3.9).

Plain functions over arrays (scipy.signal style) plus the per-measurement extractor;
every number comes from :class:`FeatureConfig` (``conf/features/``).
"""

from pipeline.features.bands import PeakBands, bands_from_frequencies, fit_bands
from pipeline.features.config import FeatureConfig
from pipeline.features.dictionary import PSD_SIGNALS, data_dictionary, feature_columns
from pipeline.features.extract import (
    REASONS_COLUMN,
    FeatureResult,
    extract_features,
    extract_table,
    features_from_arrays,
    fit_bands_from_measurements,
    peak_candidates,
    write_feature_table,
)
from pipeline.features.orbit import fft_integrate, fit_ellipse, orbit_metrics, polar
from pipeline.features.psd import band_rms, find_psd_peaks, select_peaks, welch_displacement_psd

__all__ = [
    "FeatureConfig",
    "FeatureResult",
    "PSD_SIGNALS",
    "PeakBands",
    "REASONS_COLUMN",
    "band_rms",
    "bands_from_frequencies",
    "data_dictionary",
    "extract_features",
    "extract_table",
    "feature_columns",
    "features_from_arrays",
    "fft_integrate",
    "find_psd_peaks",
    "fit_bands",
    "fit_bands_from_measurements",
    "fit_ellipse",
    "orbit_metrics",
    "peak_candidates",
    "polar",
    "select_peaks",
    "welch_displacement_psd",
    "write_feature_table",
]
