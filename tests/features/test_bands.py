"""Peak alignment: ``peakN`` stays on the same mode when a fault shifts or removes one."""

import numpy as np
import pytest

from pipeline.features.bands import PeakBands, bands_from_frequencies, cluster_frequencies, fit_bands
from pipeline.features.config import FeatureConfig
from pipeline.features.extract import extract_features, fit_bands_from_measurements
from pipeline.features.psd import find_psd_peaks, select_peaks
from pipeline.features.synthetic import DEFAULT_MODES, synthetic_test

F = np.arange(0, 25, 0.146)


def _psd(modes):
    P = 1e-4 * np.ones_like(F)
    for f0, mag in modes:
        P += mag / (1 + ((F - f0) / 0.4) ** 2)
    return P


def test_band_assignment_follows_shifted_mode():
    rng = np.random.default_rng(0)
    base = [_psd([(5 + 0.1 * rng.standard_normal(), 2.0), (9 + 0.1 * rng.standard_normal(), 1.5), (14, 1.0)])
            for _ in range(5)]
    runs = [find_psd_peaks(F, P).freq[:3] for P in base]
    bands = fit_bands({"stop.F2R_z": runs}, n_bands=3)
    edges = bands.get("stop.F2R_z")
    assert edges.size == 4 and 5.5 < edges[1] < 8.5 and 9.5 < edges[2] < 13.5
    # Fault: mode 1 vanishes, mode 2 moves up by 1 Hz and outgrows everything.
    faulty = find_psd_peaks(F, _psd([(10.0, 4.0), (14.3, 1.0)]))
    aligned = select_peaks(faulty, 3, edges=edges)
    assert np.isnan(aligned.freq[0])
    assert aligned.freq[1] == pytest.approx(10.0, abs=0.15)
    assert aligned.freq[2] == pytest.approx(14.3, abs=0.15)
    naive = select_peaks(faulty, 3)  # without bands, peak1 would be the shifted mode 2
    assert naive.freq[0] == pytest.approx(10.0, abs=0.15)


def test_clusters_need_support_and_bands_roundtrip(tmp_path):
    runs = [np.array([5.0, 9.0, 14.0]), np.array([5.1, 9.1, 3.0]), np.array([4.9, 8.9, 14.1]), np.array([5, 9, 14.2])]
    cl = cluster_frequencies(runs, max_bands=3, min_support=0.5)
    assert [round(float(c.mean())) for c in cl] == [5, 9, 14]  # the lone 3 Hz peak is spurious
    b = PeakBands(edges={"start.F1R_z": bands_from_frequencies([5, 9, 14])})
    np.testing.assert_allclose(b.get("start.F1R_z"), [1.5, 7.0, 11.5, 20.0])
    assert b.get("start.nothing") is None
    b.save(tmp_path / "bands.json")
    np.testing.assert_allclose(PeakBands.load(tmp_path / "bands.json").get("start.F1R_z"), b.get("start.F1R_z"))


def test_fitted_bands_align_measurements_when_a_mode_shifts():
    cfg = FeatureConfig()
    baseline = [synthetic_test(30.0, seed=s) for s in range(3)]  # short: start, 9 s steady, stop
    bands = fit_bands_from_measurements(baseline, cfg)
    key = "stop.F1R_z"
    assert bands.get(key) is not None and bands.get(key).size == 4
    (f1, z1, s1), (f2, z2, s2), mode3 = DEFAULT_MODES
    shifted = synthetic_test(30.0, seed=7, modes=((f2 * 1.08, z2, s2), mode3))  # mode 1 gone, mode 2 +8 %
    r = extract_features(shifted, cfg, bands)
    assert np.isnan(r.values[f"{key}.peak1.freq"])
    assert r.values[f"{key}.peak2.freq"] == pytest.approx(f2 * 1.08, rel=0.03)
    assert r.values[f"{key}.peak3.freq"] == pytest.approx(mode3[0], rel=0.03)
    assert "band" in r.reason(f"{key}.peak1.freq")
    unaligned = extract_features(shifted, cfg)
    assert unaligned.values[f"{key}.peak1.freq"] == pytest.approx(f2 * 1.08, rel=0.03)
