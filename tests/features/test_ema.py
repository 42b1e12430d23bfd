"""EMA on a hand-built 4-DOF M/K/C chain with modes from its state-space eigenvalues."""

import numpy as np
import pytest
from scipy import signal

from pipeline.features.config import EMAConfig
from pipeline.features.ema import auto_mac, csac, csf, exponential_window, frf_h1, hammer_frf, identify_modes

FS = 1200.0


def _chain():
    M = np.diag([400.0, 300.0, 350.0, 250.0])
    K = np.array([[2.0, -1, 0, 0], [-1, 2, -1, 0], [0, -1, 2, -1], [0, 0, -1, 1.5]]) * 1.2e6
    C = 4e-4 * K + 0.8 * M  # proportional: real modes to compare shapes with
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((4, 4)), np.eye(4)], [-Minv @ K, -Minv @ C]])
    lam, V = np.linalg.eig(A)
    keep = lam.imag > 0
    lam, V = lam[keep], V[:4, keep]
    o = np.argsort(np.abs(lam))
    lam, V = lam[o], V[:, o]
    B = np.vstack([np.zeros((4, 1)), Minv[:, [0]]])
    Cout = np.hstack([-Minv @ K, -Minv @ C])  # accelerations
    return (A, B, Cout, Minv[:, [0]]), np.abs(lam) / (2 * np.pi), -lam.real / np.abs(lam), np.real(V)


@pytest.fixture(scope="module")
def hammer():
    ss, fn, zeta, shapes = _chain()
    T, n_imp = 4.0, 5
    t = np.arange(int(T * n_imp * FS)) / FS
    force = np.zeros_like(t)
    for i in range(n_imp):  # 5 ms half-sine blows (thesis Figure 69)
        s = (t - (i * T + 0.5)) / 0.005
        force += np.where((s >= 0) & (s <= 1), 1000 * np.sin(np.pi * np.clip(s, 0, 1)), 0.0)
    _, acc, _ = signal.lsim(ss, force, t)  # exact for piecewise-linear input
    acc = acc + 1e-4 * np.random.default_rng(0).standard_normal(acc.shape)
    return force, acc, fn, zeta, shapes


def test_exponential_window_is_the_thesis_recipe():
    w, tau = exponential_window(4800)
    assert w[0] == 1.0 and w[-1] == pytest.approx(0.001)
    np.testing.assert_allclose(w, signal.windows.exponential(4800, 0, -(4799) / np.log(0.001), False))


def test_frf_of_a_single_dof_matches_theory():
    m, k, c = 10.0, 4e4, 20.0
    t = np.arange(int(8 * FS)) / FS
    s = t / 0.005
    # Half-sine with zero ends: its sample sum equals the impulse lsim integrates.
    f = np.where(s <= 1, 100.0 * np.sin(np.pi * np.clip(s, 0, 1)), 0.0)
    _, x, _ = signal.lsim(([1.0], [m, c, k]), f, t)
    frf = frf_h1(f, x, FS, nperseg=t.size, window="rect", sensor="disp")
    om = 2 * np.pi * frf.f
    H = 1 / (k - m * om**2 + 1j * c * om)
    band = (frf.f > 1) & (frf.f < 40)
    np.testing.assert_allclose(np.abs(frf.receptance[band, 0]), np.abs(H[band]), rtol=0.02)
    np.testing.assert_allclose(frf.accelerance[band, 0], -(om[band] ** 2) * frf.receptance[band, 0])


def test_modes_of_the_chain(hammer):
    force, acc, fn, zeta, shapes = hammer
    frf = hammer_frf(force, acc, FS, EMAConfig(record_s=3.9))
    assert frf.n_records >= 4 and np.isfinite(frf.tau_s)
    assert np.all(frf.coherence[(frf.f > 2) & (frf.f < 25)] > 0.9)
    fit = identify_modes(frf.f, frf.receptance, (1.0, 25.0), tau_s=frf.tau_s)
    assert fit.freq.size == 4
    np.testing.assert_allclose(fit.freq, fn, rtol=0.01)
    np.testing.assert_allclose(fit.damping, zeta, rtol=0.10)
    # Identified shapes against the model's: the MAC diagonal.
    true = shapes / np.linalg.norm(shapes, axis=0)
    mac = np.abs(true.T @ fit.shapes) ** 2
    assert np.all(np.diag(mac) > 0.98)
    assert np.all(fit.auto_mac[~np.eye(4, dtype=bool)] < 0.2)
    assert np.all(fit.csac > 0.95) and np.all(fit.csf > 0.95)
    assert fit.stab.stable.any() and fit.stab.order.max() >= 10


def test_window_correction_matters(hammer):
    force, acc, fn, zeta, _ = hammer
    frf = hammer_frf(force, acc, FS, EMAConfig(record_s=3.9))
    raw = identify_modes(frf.f, frf.receptance, (1.0, 25.0))  # forgetting the window's 1/τ
    assert np.all(raw.damping > zeta * 1.2)


def test_correlation_criteria_definitions():
    rng = np.random.default_rng(0)
    H = rng.standard_normal((50, 3)) + 1j * rng.standard_normal((50, 3))
    np.testing.assert_allclose(csac(H, 2.0 * H), 1.0)  # shape only
    np.testing.assert_allclose(csf(H, 2.0 * H), 0.8)  # 2·2/(1+4): amplitude counts
    np.testing.assert_allclose(csf(H, H), 1.0)
    P = np.linalg.qr(rng.standard_normal((6, 3)))[0]
    np.testing.assert_allclose(auto_mac(P), np.eye(3), atol=1e-12)
    same = np.column_stack([P[:, 0], -3 * P[:, 0]])
    np.testing.assert_allclose(auto_mac(same), np.ones((2, 2)))
