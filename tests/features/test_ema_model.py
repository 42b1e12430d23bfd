"""EMA against the screen model: simulated hammer impacts must give back the model's own
modes (frequency within 1 %, damping within 10 %), through the Measurement path."""

import numpy as np
import pandas as pd
import pytest

from pipeline.dynamics import Isolators, ScreenParams, impulse_response, modal_analysis
from pipeline.features import FeatureConfig, extract_features
from pipeline.io.measurement import Measurement
from pipeline.names import SENSOR_CHANNELS

FS = 1200.0


@pytest.fixture(scope="module")
def screen():
    # The package docstring's test screen (Appendix I values).
    return ScreenParams(mass=1720, Jy=1698.5, Jx=673.8, a=1.144, b=1.886, c=0.676, w=1.125,
                        isolators=Isolators(kz=330e3, kx=165e3, cz=1650, cx=825))


@pytest.mark.parametrize("stiffness", [1.0, 0.75])
def test_hammer_on_model_returns_model_modes(screen, stiffness):
    p = screen if stiffness == 1.0 else screen.with_isolators(screen.isolators.scaled(kz=stiffness, kx=stiffness))
    modes = modal_analysis(p)
    T = 6.0
    force, resp = impulse_response(p, impacts=tuple(0.5 + T * i for i in range(4)), duration=4 * T + 0.6, fs=FS)
    rng = np.random.default_rng(1)
    acc = resp.acc + 1e-3 * np.abs(resp.acc).max() * rng.standard_normal(resp.acc.shape)
    data = pd.DataFrame(acc, columns=list(SENSOR_CHANNELS))
    data["force"] = force
    m = Measurement(data=data, fs=FS, meta={"source": "simulated", "test": "hammer"})
    cfg = FeatureConfig()
    res = extract_features(m, cfg, keep_details=True)
    fn = np.array([md.freq_hz for md in modes])
    zeta = np.array([md.damping_ratio for md in modes])
    got_f = np.array([res.values[f"ema.rbm{k}.freq"] for k in range(1, len(modes) + 1)])
    got_z = np.array([res.values[f"ema.rbm{k}.damping"] for k in range(1, len(modes) + 1)])
    np.testing.assert_allclose(got_f, fn, rtol=0.01)
    np.testing.assert_allclose(got_z, zeta, rtol=0.10)
    fit = res.details["ema"]["rbm"]
    assert np.all(fit.csac > 0.9) and np.all(fit.csf > 0.9)
    # No speed channel in a hammer record: operating features are NaN, with the reason.
    assert np.isnan(res.values["stop.F1R_z.psd_rms"]) and "speed" in res.reason("stop.F1R_z.psd_rms")
