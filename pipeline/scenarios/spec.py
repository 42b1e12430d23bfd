"""One simulated run, fully described: labels, nuisances and seed."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

from pipeline.names import CORNERS


@dataclass(frozen=True)
class RunSpec:
    """Everything that makes one simulated run what it is.

    Stiffness changes are fractions (``-0.2`` = 20 % softer), per corner in ``CORNERS``
    order; ``dk`` is the vertical change and ``dkx`` the horizontal one.
    """

    run_id: str
    dataset: str                      # sensitivity | training | holdout
    group: int                        # scenario id: repeats of one scenario share it
    repeat: int
    seed: int
    preset: str
    fault_corner: str = "none"
    sweep: str = ""                   # sensitivity grid: baseline | all | <corner>
    dk: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    dkx: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    scatter: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    mass_change: float = 0.0
    cg_shift_x: float = 0.0
    cg_shift_z: float = 0.0
    iso_temp_c: float = 12.0
    motor_temp_c: float = 12.0
    speed_factor: float = 1.0
    weight_setting: float = 1.0
    phase_mismatch_deg: float = 0.0
    speed_mismatch: float = 0.0
    sensor_family: str = "model"
    noise_rms: float = 0.0            # m/s^2
    coastdown: str = "linear"
    dofs: int = 4                     # rigid-body model: 4 (the thesis's) or 6 (lateral bounce and yaw too)
    lift_off: str = ""                # isolator kinds that cannot pull (comma-separated); "" = the linear model
    extra: dict = field(default_factory=dict, compare=False, hash=False)

    def row(self) -> dict:
        """Flat record for ``runs.parquet``: one column per label and nuisance."""
        d = asdict(self)
        d.pop("extra")
        for name in ("dk", "dkx", "scatter"):
            vals = d.pop(name)
            for c, v in zip(CORNERS, vals):
                d[f"{name}_{c}"] = float(v)
        return d
