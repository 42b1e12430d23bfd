"""Names every part of screenwatch shares (DESIGN.md, "Names everybody shares").

Corners follow the thesis (Figure 22/52): F1 is the feed end, F2 the discharge end,
L/R are seen looking from feed to discharge.  Model axes: ``x`` horizontal, positive
from feed towards discharge; ``y`` lateral, positive to the left; ``z`` vertical, up.
"""

from __future__ import annotations

CORNERS: tuple[str, ...] = ("F1R", "F1L", "F2R", "F2L")
DIRECTIONS: tuple[str, ...] = ("z", "x")

#: The 8 accelerometer channels, m/s², positive along the model axes.
SENSOR_CHANNELS: tuple[str, ...] = tuple(f"{c}_{d}" for c in CORNERS for d in DIRECTIONS)

#: Speed channels (rpm) of the two motors, and the modal-hammer force channel (N).
RPM_CHANNELS: tuple[str, ...] = ("rpm_L", "rpm_R")
FORCE_CHANNEL = "force"

#: Rigid-body motion signals (thesis 3.9.4 step 2): name -> (minuend, subtrahend).
RBM_SIGNALS: dict[str, tuple[str, str]] = {
    "pitch_L": ("F2L_z", "F1L_z"),
    "pitch_R": ("F2R_z", "F1R_z"),
    "roll_F1": ("F1L_z", "F1R_z"),
    "roll_F2": ("F2L_z", "F2R_z"),
    "yaw_F1": ("F1L_x", "F1R_x"),
    "yaw_F2": ("F2L_x", "F2R_x"),
}

PHASES: tuple[str, ...] = ("start", "steady", "stop")

#: Below this speed the weights 'see-saw' and PSDs are not taken (thesis 3.9.4).
MIN_PSD_RPM = 200.0

FAULT_CLASSES: tuple[str, ...] = ("none", "F1R", "F1L", "F2R", "F2L", "all")
DK_COLUMNS: tuple[str, ...] = tuple(f"dk_{c}" for c in CORNERS)

#: Isolator types the thesis tested (Appendix B); this order is the ``input.type_*`` column order.
ISOLATOR_KINDS: tuple[str, ...] = ("resatec", "coil", "rubber")

#: Vertical law of a Resatec in the training engine (``scenarios.resatec_law``): the 4-DOF model's
#: spring, or the virtual rig's preloaded softplus mount (pipeline.dynamics.contact.softplus_laws)
RESATEC_LAWS: tuple[str, ...] = ("linear", "softplus")

SOURCES: tuple[str, ...] = ("simulated", "rig", "real")
SENSOR_FAMILIES: tuple[str, ...] = ("ICP", "Dysinet", "IFM")


def channel(corner: str, direction: str) -> str:
    """Channel name of a corner and direction, e.g. ``channel("F2R", "z") == "F2R_z"``."""
    if corner not in CORNERS:
        raise ValueError(f"unknown corner {corner!r}; expected one of {CORNERS}")
    if direction not in DIRECTIONS:
        raise ValueError(f"unknown direction {direction!r}; expected one of {DIRECTIONS}")
    return f"{corner}_{direction}"

#: Environment variable naming one repro, whose train stages share one MLflow parent run
#: (``screenwatch pipeline`` sets it; pipeline.learn.tracking.repro_key reads it).
REPRO_ENV = "SCREENWATCH_REPRO_ID"
