"""The rig built from the committed calibration table sits where the calibration put it."""

import numpy as np
import pytest
import yaml

from pipeline.config import compose, to_dict
from pipeline.dynamics.calibration import pair_modes
from pipeline.dynamics.config import screen_from_cfg
from pipeline.names import CORNERS
from pipeline.paths import repo_root
from pipeline.rig.campaign import Campaign
from pipeline.rig.twin import TwinParams, linear_modes, static_equilibrium

TABLE_8 = {  # config: ((label, twin dof, Hz cold, Hz hot), ...)
    2: (("RBM 1", "z", 5.59, 5.30), ("RBM 2", "pitch", 9.17, 8.97), ("RBM 3", "lateral", 19.37, 19.46)),
    5: (("RBM 1", "z", 2.82, 2.82), ("RBM 2", "roll", 4.47, 4.40), ("RBM 3", "pitch", 5.16, 5.16)),
    9: (("RBM 1", "z", 5.06, 4.75), ("RBM 2", "roll", 5.63, 5.17), ("RBM 3", "pitch", 8.34, 7.82)),
}


class _NoScatter:
    def standard_normal(self):
        return 0.0


@pytest.fixture(scope="module")
def camp():
    cfg = to_dict(compose([]))
    return Campaign(cfg["campaign"], screen_from_cfg(cfg), cfg["exciter"])


def _twin(camp, n, cond):
    temps = {k: float(v) for k, v in camp.configs[n][cond]["temperatures"].items()}
    return TwinParams(camp.screen_for(n), camp.corner_laws(n, temps, _NoScatter()), Jz=camp.yaw_inertia(n))


@pytest.mark.parametrize("n", [2, 5, 9])
@pytest.mark.parametrize("cond", ["cold", "hot"])
def test_rig_twin_modes_match_table_8_within_5_percent(camp, n, cond):
    modes = linear_modes(_twin(camp, n, cond))
    targets = TABLE_8[n]
    pairs = pair_modes(modes, [t[1] for t in targets])
    for label, dof, cold, hot in targets:
        want = cold if cond == "cold" else hot
        assert pairs[dof].freq_hz == pytest.approx(want, rel=0.05), (n, cond, label, pairs[dof].freq_hz)


def test_rig_static_compression_is_the_calibrated_one(camp):
    """Cold, at Table 6's temperatures: each corner law carries the fitted load at the
    fitted compression (the 6-DOF fit's static model), to 0.2 mm."""
    table = yaml.safe_load((repo_root() / "conf/campaign/calibrated_twin.yaml").read_text())["configs"]
    for n in range(1, 10):
        tp = _twin(camp, n, "cold")
        d = -(static_equilibrium(tp) @ tp.corner_jacobian()[:, 8:12]) * 1e3
        want = np.array([table[n]["cold"]["corners"][c]["static_mm"] for c in CORNERS])
        np.testing.assert_allclose(d, want, atol=0.2, err_msg=f"config {n}")
