"""`screenwatch plot-features`: a feature PNG per measurement, and a clear refusal."""

import pytest

from pipeline.config import compose
from pipeline.dynamics import Envelope, Excitation, Isolators, ScreenParams, SideMotors, simulate_run
from pipeline.io.measurement import write_measurement
from pipeline.stages import plot_features


def test_writes_one_png_per_measurement(tmp_path):
    p = ScreenParams(mass=1720, Jy=1698.5, Jx=673.8, a=1.144, b=1.886, c=0.676, w=1.125,
                     isolators=Isolators(kz=330e3, kx=165e3, cz=1650, cx=825))
    ex = Excitation(SideMotors(working_moment=9.06, alpha_deg=50, e=0.614, f=0.527),
                    Envelope(rpm_op=960, t_stat=1, t_up=4, t_down=10, duration=30))
    path = write_measurement(simulate_run(p, ex), tmp_path / "run.parquet")
    out = plot_features.run(compose([f"plot.inputs=[{path}]", f"plot.out_dir={tmp_path / 'png'}"]))
    assert [q.name for q in out] == ["run.png"]
    assert (tmp_path / "png" / "run.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_refuses_empty_inputs():
    with pytest.raises(ValueError, match="plot.inputs is empty"):
        plot_features.run(compose([]))
