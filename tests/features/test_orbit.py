"""Orbit features: FFT integration, polar metrics and the ellipse fit agree on a known ellipse."""

import numpy as np
import pytest

from pipeline.features.orbit import fft_integrate, fit_ellipse, orbit_metrics, prev_fast_len

FS = 1200.0


def _ellipse_acc(a_mm, b_mm, theta_deg, f0, duration, noise=0.0, seed=0):
    t = np.arange(int(duration * FS)) / FS
    th, w = np.radians(theta_deg), 2 * np.pi * f0
    c, s = np.cos(w * t + 0.3), np.sin(w * t + 0.3)
    x = 1e-3 * (a_mm * np.cos(th) * c - b_mm * np.sin(th) * s)  # Eq. 6, m
    z = 1e-3 * (a_mm * np.sin(th) * c + b_mm * np.cos(th) * s)  # Eq. 7, m
    rng = np.random.default_rng(seed)
    ax, az = -(w**2) * x, -(w**2) * z
    return ax + noise * rng.standard_normal(t.size), az + noise * rng.standard_normal(t.size)


def test_fft_integrate_sine_band_limited():
    t = np.arange(int(10 * FS)) / FS
    w = 2 * np.pi * 16.0
    a = np.sin(w * t) + 3 * np.sin(2 * np.pi * 2.0 * t)  # 2 Hz lies outside 12-20 Hz
    d = fft_integrate(a, FS, band=(12, 20))
    np.testing.assert_allclose(d, -np.sin(w * t[: d.size]) / w**2, atol=1e-3 / w**2)


def test_prev_fast_len():
    assert prev_fast_len(24000) == 24000
    n = prev_fast_len(115211)
    assert 0.99 * 115211 <= n <= 115211
    assert set(_factors(n)) <= {2, 3, 5}


def _factors(n):
    out, p = [], 2
    while n > 1:
        while n % p == 0:
            out.append(p)
            n //= p
        p += 1
    return out


@pytest.mark.parametrize("theta", [40.0, -30.0])
def test_polar_and_ellipse_agree_on_known_ellipse(theta):
    a_mm, b_mm, f0 = 3.0, 1.0, 16.4  # not a whole number of cycles: edges are trimmed
    ax, az = _ellipse_acc(a_mm, b_mm, theta, f0, 20.0, noise=0.05)
    D = fft_integrate(np.stack([ax, az]), FS, band=(12, 20), axis=-1) * 1e3
    x, z = D[0, 600:-600], D[1, 600:-600]
    polar = orbit_metrics(x, z, FS, f0)
    ell = fit_ellipse(x, z).orbit
    for o in (polar, ell):
        assert o.length == pytest.approx(2 * a_mm, rel=0.01)
        assert o.width == pytest.approx(2 * b_mm, rel=0.01)
        assert o.angle == pytest.approx(theta, abs=0.5)


def test_ellipse_fit_recovers_centre_and_geometric_refinement():
    t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    th = np.radians(25)
    rng = np.random.default_rng(2)
    x = 0.5 + 4 * np.cos(th) * np.cos(t) - 1.5 * np.sin(th) * np.sin(t) + 0.02 * rng.standard_normal(t.size)
    z = -0.2 + 4 * np.sin(th) * np.cos(t) + 1.5 * np.cos(th) * np.sin(t) + 0.02 * rng.standard_normal(t.size)
    e = fit_ellipse(x, z)
    assert (e.xc, e.zc) == (pytest.approx(0.5, abs=0.01), pytest.approx(-0.2, abs=0.01))
    assert (e.a, e.b, e.theta) == (pytest.approx(4, rel=0.005), pytest.approx(1.5, rel=0.01), pytest.approx(25, abs=0.3))


def test_thin_orbit_width_is_not_biased_by_sampling():
    # Near the minor axis of a thin orbit r changes fast; the extrema are refined.
    ax, az = _ellipse_acc(5.0, 0.25, 20.0, 16.5, 10.0)
    D = fft_integrate(np.stack([ax, az]), FS, band=(12, 20), axis=-1) * 1e3
    o = orbit_metrics(D[0, 600:-600], D[1, 600:-600], FS, 16.5)
    assert o.width == pytest.approx(0.5, rel=0.01) and o.length == pytest.approx(10.0, rel=0.005)
