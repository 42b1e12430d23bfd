"""PSD recipe and peak features against answers known in closed form."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pipeline.features.psd import band_rms, find_psd_peaks, select_peaks, welch_displacement_psd

FS = 1200.0


@pytest.mark.parametrize("decimate", [1, 8])
def test_sine_displacement_rms(decimate):
    # a(t) = A sin(ωt) is a displacement of amplitude A/ω², RMS A/(√2 ω²).
    A, f0 = 2.0, 12.0
    t = np.arange(int(30 * FS)) / FS
    a = A * np.sin(2 * np.pi * f0 * t)
    f, P = welch_displacement_psd(a, FS, nperseg=2048, noverlap=1536, nfft=8192, decimate=decimate)
    rms_mm = band_rms(f, P, (1.5, 20.0))
    expected_mm = 1e3 * A / (2 * np.pi * f0) ** 2 / np.sqrt(2)
    assert rms_mm == pytest.approx(expected_mm, rel=0.02)
    assert f[np.argmax(np.where(f > 1.5, P, 0))] == pytest.approx(f0, abs=0.15)


def test_units_and_grid():
    x = np.random.default_rng(0).standard_normal((6000, 3))
    f, Pmm = welch_displacement_psd(x, FS)
    _, Pm = welch_displacement_psd(x, FS, units="m")
    assert Pmm.shape == (4097, 3)
    assert f[1] == pytest.approx(FS / 8192)  # ~0.146 Hz, the thesis's ~0.15 Hz
    np.testing.assert_allclose(Pmm[1:], 1e6 * Pm[1:])
    assert np.all(Pmm[0] == 0)


def test_decimated_welch_matches_full_rate_in_band():
    # Chirp through the band plus strong out-of-band content that must not alias in.
    rng = np.random.default_rng(1)
    t = np.arange(int(12 * FS)) / FS
    x = np.sin(2 * np.pi * (3 + 0.7 * t) * t) + 5 * np.sin(2 * np.pi * 137 * t) + 0.1 * rng.standard_normal(t.size)
    x = np.column_stack([x, -x])
    f1, P1 = welch_displacement_psd(x, FS, decimate=1)
    f8, P8 = welch_displacement_psd(x, FS, decimate=8)
    s1, s8 = (f1 >= 1.5) & (f1 <= 20), (f8 >= 1.5) & (f8 <= 20)
    np.testing.assert_allclose(f8[s8], f1[s1])
    np.testing.assert_allclose(P8[s8], P1[s1], rtol=0.01, atol=1e-3 * P1[s1].max())


def test_decimate_must_divide():
    with pytest.raises(ValueError, match="must divide"):
        welch_displacement_psd(np.zeros(5000), FS, nperseg=2048, noverlap=1536, nfft=8192, decimate=3)


def _lorentz(f, A, f0, g):
    return A / (1 + ((f - f0) / g) ** 2)


def test_peak_of_known_width_and_rms():
    f = np.arange(0, 40, 0.01)
    A, f0, g = 3.0, 10.0, 0.5
    P = _lorentz(f, A, f0, g)
    pk = find_psd_peaks(f, P)
    u = np.sqrt(np.sqrt(2) - 1)  # P = A/√2 where ((f - f0)/γ)² = √2 - 1
    assert len(pk) == 1
    assert pk.freq[0] == pytest.approx(f0)
    assert pk.mag[0] == pytest.approx(A)
    assert pk.width[0] == pytest.approx(2 * g * u, rel=1e-3)
    assert pk.left[0] == pytest.approx(f0 - g * u, abs=1e-3)
    assert pk.rms[0] == pytest.approx(np.sqrt(2 * A * g * np.arctan(u)), rel=1e-3)


def test_three_largest_peaks_and_ripple():
    f = np.arange(0, 30, 0.05)
    P = _lorentz(f, 1, 4, 0.3) + _lorentz(f, 3, 8, 0.3) + _lorentz(f, 2, 13, 0.3) + _lorentz(f, 0.5, 17, 0.3)
    P = P + 1e-4 * np.sin(40 * f) ** 2  # ripple far below 1 % prominence
    pk = find_psd_peaks(f, P, n_candidates=8)
    assert len(pk) == 4
    np.testing.assert_allclose(pk.freq, [8, 13, 4, 17], atol=0.06)  # largest first
    sel = select_peaks(pk, 3)  # the 3 largest, in frequency order
    np.testing.assert_allclose(sel.freq, [4, 8, 13], atol=0.06)
    sel = select_peaks(pk, 3, order="magnitude")
    np.testing.assert_allclose(sel.freq, [8, 13, 4], atol=0.06)
    none = select_peaks(find_psd_peaks(f, np.ones_like(f)), 3)
    assert np.all(np.isnan(none.freq))


def test_peaks_outside_search_band_are_ignored():
    f = np.arange(0, 30, 0.05)
    P = _lorentz(f, 10, 1.0, 0.2) + _lorentz(f, 1, 9, 0.3) + _lorentz(f, 10, 25, 0.3)
    pk = find_psd_peaks(f, P, search_band=(1.5, 20.0))
    np.testing.assert_allclose(pk.freq, [9.0], atol=0.06)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(st.floats(2.0, 19.0), st.floats(0.1, 10.0)), min_size=0, max_size=6),
    st.lists(st.floats(2.0, 19.0), min_size=1, max_size=3, unique=True),
)
def test_slots_always_hold_n_peaks_inside_their_bands(modes, centres):
    f = np.arange(0, 25, 0.146)
    P = 1e-3 + sum(m / (1 + ((f - f0) / 0.3) ** 2) for f0, m in modes) * np.ones_like(f)
    edges = np.concatenate(([1.5], np.sort(centres), [20.0]))
    cands = find_psd_peaks(f, P)
    sel = select_peaks(cands, 3, edges=edges)
    assert len(sel) == 3
    for k in range(3):
        band = (cands.freq >= edges[k]) & (cands.freq < edges[k + 1]) if k < edges.size - 1 else np.zeros(len(cands), bool)
        # a slot is empty exactly when its band has no candidate, else it holds the band's largest
        assert np.isfinite(sel.freq[k]) == band.any()
        if band.any():
            assert sel.mag[k] == cands.mag[band].max()
            assert edges[k] <= sel.freq[k] < edges[k + 1]
            assert sel.left[k] <= sel.freq[k] <= sel.right[k]
            assert sel.rms[k] >= 0 and sel.width[k] > 0


def test_a_band_with_two_peaks_slots_the_larger():
    f = np.arange(0, 25, 0.05)
    P = 1e-3 + 1.0 / (1 + ((f - 4.0) / 0.2) ** 2) + 3.0 / (1 + ((f - 6.0) / 0.2) ** 2) + 2.0 / (1 + ((f - 12.0) / 0.2) ** 2)
    sel = select_peaks(find_psd_peaks(f, P), 3, edges=np.array([1.5, 8.0, 10.0, 20.0]))
    np.testing.assert_allclose(sel.freq[0], 6.0, atol=0.05)       # 6 Hz over the smaller 4 Hz in [1.5, 8)
    assert np.isnan(sel.freq[1])                                  # nothing in [8, 10)
    np.testing.assert_allclose(sel.freq[2], 12.0, atol=0.05)
