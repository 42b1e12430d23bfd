import numpy as np
import pytest

from pipeline.io import conditioning as cond
from pipeline.io.config import AnomalyConfig, IngestConfig, SaturationConfig


def test_one_g_is_standard_gravity():
    assert cond.to_si(np.ones(3), "g", "accel").tolist() == [9.80665] * 3
    assert cond.to_si(np.ones(1), "m/s²", "accel")[0] == 1.0
    assert cond.to_si(np.ones(1), "kN", "force")[0] == 1000.0


def test_sign_flip_for_sensor_facing_minus_x():
    x = np.array([1.0, -2.0])
    np.testing.assert_array_equal(cond.to_si(x, "g", "accel", sign=-1), -9.80665 * x)


def test_unknown_unit():
    with pytest.raises(KeyError, match="furlong"):
        cond.to_si(np.ones(1), "furlong", "accel")


def test_lowpass_resample_keeps_amplitude_and_frequency():
    fs_in, f0, A = 99974.0, 40.0, 3.0
    t = np.arange(int(2.0 * fs_in)) / fs_in
    x = A * np.sin(2 * np.pi * f0 * t) + 0.5 * np.sin(2 * np.pi * 5000 * t)  # 5 kHz must go
    y = cond.lowpass_resample(np.column_stack([x, -x]), fs_in, 1200.0)
    assert y.shape == (int(np.floor((t[-1]) * 1200)) + 1, 2)
    mid = y[200:-200, 0]
    tt = np.arange(y.shape[0])[200:-200] / 1200
    np.testing.assert_allclose(mid, A * np.sin(2 * np.pi * f0 * tt), atol=0.01 * A)
    spec = np.abs(np.fft.rfft(y[:, 0] * np.hanning(len(y))))
    assert np.fft.rfftfreq(len(y), 1 / 1200)[np.argmax(spec)] == pytest.approx(f0, abs=1.0)
    np.testing.assert_allclose(y[:, 1], -y[:, 0])


def test_true_clock_matters():
    """Assuming 100 kHz when the clock is 99 974 Hz drifts by 0.026 % (Appendix M)."""
    fs_true = 99974.0
    t = np.arange(int(60 * fs_true)) / fs_true
    x = np.sin(2 * np.pi * 10 * t)
    want = np.sin(2 * np.pi * 10 * np.arange(int(59 * 1200)) / 1200)[-1200:]
    good = cond.lowpass_resample(x, fs_true, 1200.0)[int(58 * 1200) : int(59 * 1200)]
    bad = cond.lowpass_resample(x, 100000.0, 1200.0)
    bad = bad[int(58 * 1200) : int(59 * 1200)]
    np.testing.assert_allclose(good, want, atol=0.01)
    assert np.max(np.abs(bad - want)) > 0.3  # 15 ms late after a minute: 0.9 rad at 10 Hz


def test_pulses_to_rpm():
    fs = 99974.0
    edges = np.arange(0.1, 3.0, 1 / 16)
    tau = np.arange(int(3.0 * fs)) / fs
    from pipeline.io.ifm import pulse_wave

    x = pulse_wave(tau, edges)
    e = cond.pulse_edges(x, fs)
    np.testing.assert_allclose(e, edges[: len(e)], atol=2 / fs)
    rpm = cond.rpm_from_edges(e, np.array([0.05, 1.0, 2.0, 3.5]))
    assert rpm[1] == pytest.approx(960.0, rel=1e-3) and rpm[2] == pytest.approx(960.0, rel=1e-3)
    assert rpm[0] == 0 and rpm[3] == 0


def test_known_lag_recovered():
    fs = 1200.0
    rng = np.random.default_rng(3)
    t = np.arange(int(25 * fs)) / fs
    f = np.clip(t - 6, 0, 8) * 2
    ref = np.sin(2 * np.pi * np.cumsum(f) / fs) * np.clip(t - 6, 0, 3) + 0.01 * rng.standard_normal(t.size)
    lag = 2626  # Appendix M's offset, IFM leading
    sig = np.concatenate([ref[lag:], np.zeros(lag)])  # events come `lag` samples earlier: sig leads
    got, peak, _ = cond.estimate_lag(ref[:, None], sig[:, None], fs, IngestConfig().sync)
    assert got == -lag and peak > 0.95
    back, pad = cond.shift_to(sig, got, len(ref))
    assert pad[:lag].all() and not pad[lag:].any()  # zeros padded at the start, as in the thesis
    np.testing.assert_allclose(back[lag:], ref[lag:])


def test_clipped_sine_flagged_clean_sine_not():
    fs = 1200.0
    t = np.arange(int(10 * fs)) / fs
    clean = 200 * np.sin(2 * np.pi * 16 * t)
    assert cond.detect_saturation(clean, fs) == []
    limit = 50 * 9.80665
    clipped = np.clip(clean * 4 * ((t > 4) & (t < 5)) + clean, -limit, limit)
    spans = cond.detect_saturation(clipped, fs, SaturationConfig())
    assert len(spans) == 1 and 3.95 < spans[0][0] < 4.1 and 5.0 <= spans[0][1] < 5.3


def test_shock_spike_flagged():
    fs = 1200.0
    t = np.arange(int(10 * fs)) / fs
    x = 20 * np.sin(2 * np.pi * 16 * t)
    x[6000] += 300.0
    spans = cond.detect_saturation(x, fs)
    assert len(spans) == 1 and spans[0][0] == pytest.approx(6000 / fs, abs=2 / fs)


def test_anomaly_detected_where_it_is():
    fs = 1200.0
    t = np.arange(int(30 * fs)) / fs
    ref = 10 * np.sin(2 * np.pi * 16 * t)
    sig = ref.copy()
    inside = (t > 12) & (t < 12.5)
    sig[inside] = 20 * np.sin(2 * np.pi * 19 * t[inside])
    for kw in ({}, {"ref": np.column_stack([ref, ref])}):
        spans = cond.detect_ifm_anomalies(np.column_stack([sig, sig]), fs, AnomalyConfig(), **kw)
        assert len(spans) == 1 and 11.6 < spans[0][0] < 12.05 and 12.45 < spans[0][1] < 12.9, spans


def test_mask_to_spans():
    m = np.zeros(100, bool)
    m[10:20] = True
    m[22:30] = True
    assert cond.mask_to_spans(m, 10.0, merge_gap_s=0.5) == [(1.0, 2.9)]
