"""FDD deflection shapes: known shapes of a synthetic two-mode system come back, with signs."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from pipeline.features.config import FeatureConfig, OdsConfig
from pipeline.features.dictionary import data_dictionary, feature_columns, ods_columns
from pipeline.features.extract import extract_features
from pipeline.features.ods import cross_spectral_matrix, fdd_peaks, first_singular, real_shape
from pipeline.features.synthetic import DEFAULT_MODES, synthetic_test
from pipeline.names import SENSOR_CHANNELS

FS = 200.0
SHAPE_A = np.array([1.0, 0.5, -0.3, 0.8])     # mode at 4 Hz
SHAPE_B = np.array([0.2, -1.0, 0.9, -0.4])    # mode at 9 Hz


def _resonator(f0: float, zeta: float, n: int, rng) -> np.ndarray:
    """White noise through a lightly damped second-order resonance at ``f0`` Hz."""
    w0 = 2 * np.pi * f0
    b, a = signal.bilinear([w0 ** 2], [1.0, 2 * zeta * w0, w0 ** 2], fs=FS)
    return signal.lfilter(b, a, rng.standard_normal(n))


def _two_mode_record(n: int = 60_000, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    qa, qb = _resonator(4.0, 0.02, n, rng), _resonator(9.0, 0.02, n, rng)
    qa, qb = qa / qa.std(), qb / qb.std()
    return np.outer(qa, SHAPE_A) + np.outer(qb, SHAPE_B) + 0.01 * rng.standard_normal((n, 4))


def test_csd_matrix_is_hermitian_and_its_diagonal_is_welch():
    x = _two_mode_record(8000)
    f, G = cross_spectral_matrix(x, FS, nperseg=512, nfft=1024)
    fw, P = signal.welch(x, FS, nperseg=512, noverlap=384, nfft=1024, axis=0)
    assert np.allclose(f, fw)
    assert G.shape == (f.size, 4, 4)
    assert np.allclose(G, np.conj(np.swapaxes(G, 1, 2)))
    assert np.allclose(np.einsum("kii->ki", G).real, P, rtol=1e-10, atol=1e-14)


@pytest.mark.parametrize("nfft", [1024, 1025])
def test_csd_matrix_is_scipys_csd_of_every_pair(nfft):
    # The matrix comes from one complex spectrogram; scipy.signal.csd, pair by pair, is the reference
    # (odd nfft: no Nyquist bin, so only DC is left undoubled).
    x = _two_mode_record(8000, seed=1)
    f, G = cross_spectral_matrix(x, FS, nperseg=512, nfft=nfft)
    for i, j in ((0, 0), (0, 3), (3, 0), (1, 2)):
        fc, Pij = signal.csd(x[:, i], x[:, j], FS, nperseg=512, noverlap=384, nfft=nfft)
        assert np.allclose(f, fc)
        assert np.allclose(G[:, i, j], Pij, rtol=1e-10, atol=1e-12 * np.abs(Pij).max())


def test_csd_matrix_decimated_keeps_the_grid():
    x = _two_mode_record(16000, seed=2)
    f1, G1 = cross_spectral_matrix(x, FS, nperseg=512, nfft=1024)
    f4, G4 = cross_spectral_matrix(x, FS, nperseg=512, nfft=1024, decimate=4)
    assert np.allclose(f4, f1[: f4.size])
    band = (f4 > 2.0) & (f4 < 11.0)       # both modes, well inside the decimated Nyquist (25 Hz)
    assert np.allclose(G4[band], G1[: f4.size][band], rtol=0.02, atol=0.02 * np.abs(G1).max())


def test_first_singular_of_a_rank_one_matrix():
    v = np.array([1.0, -2.0, 0.5j])
    G = np.outer(v, v.conj())[None] * 3.0
    s1, u1 = first_singular(G)
    assert s1[0] == pytest.approx(3.0 * np.vdot(v, v).real)
    assert abs(np.vdot(u1[0], v)) == pytest.approx(np.linalg.norm(v))


def test_real_shape_turns_the_largest_component_to_plus_one():
    u = np.exp(0.7j) * np.array([0.5, -1.0, 0.25])
    assert np.allclose(real_shape(u), [-0.5, 1.0, -0.25])
    assert np.all(np.isnan(real_shape(np.zeros(3, dtype=complex))))
    assert np.allclose(real_shape(np.array([np.nan, 2.0, -1.0])), [np.nan, 1.0, -0.5], equal_nan=True)


def test_fdd_recovers_both_mode_shapes_with_their_signs():
    x = _two_mode_record()
    peaks, shapes, spectrum = fdd_peaks(x, FS, n_peaks=2, nperseg=1024, nfft=4096, search_band=(1.5, 20.0))
    # within 2 %: the bilinear resonator sits a little low at 9 Hz, and s1 is taken as
    # displacement (divided by w^4), which moves a peak down by a fraction of its width
    assert peaks.freq == pytest.approx([4.0, 9.0], rel=0.02)
    for got, want in zip(shapes, (SHAPE_A, SHAPE_B)):
        want = want / want[np.argmax(np.abs(want))]
        assert np.allclose(got, want, atol=0.03)
    assert spectrum["s1"].shape == spectrum["f"].shape


def test_coast_phase_gives_the_low_mode_shape_and_names_a_missing_channel():
    # A 2 Hz rocking mode below the 200 rpm cut: the run-down passes it and the screen
    # swings out in it; the coast FDD must return its shape (largest component = +1).
    low = (0.9, -0.5, -0.7, 0.4, 1.0, -0.5, -0.6, 0.4)
    m = synthetic_test(40.0, seed=3, modes=DEFAULT_MODES + ((2.0, 0.03, low),))
    r = extract_features(m)
    cols = ods_columns()
    assert len(cols) == 36 and set(cols) <= set(r.values)
    assert r.values["coast.ods.peak1.freq"] == pytest.approx(2.0, abs=0.15)
    got = [r.values[f"coast.ods.peak1.shape_{c}"] for c in SENSOR_CHANNELS]
    assert np.allclose(got, low, atol=0.03)
    assert r.reason("coast.ods.peak2.shape_F1R_z") == "no peak of the first singular value for this slot"

    lost = extract_features(type(m)(m.data.drop(columns=["F2L_x"]), m.fs, m.meta))
    assert np.isnan(lost.values["coast.ods.peak1.shape_F2L_x"])
    assert lost.reason("coast.ods.peak1.shape_F2L_x") == "channel F2L_x missing"
    assert lost.values["coast.ods.peak1.shape_F1R_z"] == pytest.approx(0.9, abs=0.03)


def test_a_record_that_ends_at_the_stop_has_no_coast_and_says_so():
    m = synthetic_test(40.0, seed=3)
    rpm = m.data["rpm_L"].to_numpy()
    stop = int(np.flatnonzero(rpm > 200.0)[-1]) + 1        # the record ends where the speed drops below 200 rpm
    r = extract_features(type(m)(m.data.iloc[:stop + 100], m.fs, m.meta))
    assert np.isnan(r.values["coast.ods.peak1.freq"])
    assert r.reason("coast.ods.peak1.freq").startswith("coast phase has 100 samples, fewer than one FDD block")


def test_fdd_phases_and_decimation_are_checked():
    with pytest.raises(ValueError, match=r"features.ods.phases: unknown phase\(s\) \['steady'\]"):
        FeatureConfig.from_dict({"ods": {"phases": ["steady"]}})
    with pytest.raises(ValueError, match=r"features.ods.decimate=3 must be a positive divisor of features.ods.nperseg=4096"):
        FeatureConfig.from_dict({"ods": {"decimate": 3}})


def test_fdd_can_be_switched_off_and_every_column_is_described():
    cfg = FeatureConfig(ods=OdsConfig(enabled=False))
    assert not any(".ods." in c for c in feature_columns(cfg))
    d = data_dictionary().set_index("name")
    assert d.loc["coast.ods.peak2.shape_F1R_z", "unit"] == "1"
    assert d.loc["coast.ods.peak1.freq", "unit"] == "Hz"
    assert "below 200 rpm after the stop phase" in d.loc["coast.ods.peak1.freq", "description"]
    assert set(ods_columns()) <= set(d.index)
