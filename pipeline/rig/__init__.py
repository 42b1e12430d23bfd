"""Virtual test rig: a 6-DOF twin of the test screen, nonlinear isolators, sensor/DAQ models
and the campaign writer that stands in for the thesis's unpublished test files (issue 4).

- :mod:`pipeline.rig.isolators` force laws (compression-only coil/rubber, progressive rubber, preloaded Resatec)
- :mod:`pipeline.rig.drives` motor speeds: ramp, exponential coast-down, see-saw, desynchronisation
- :mod:`pipeline.rig.twin` the 6-DOF batch RK4 twin
- :mod:`pipeline.rig.sensors` ICP / Dysinet / IFM / pick-up models
- :mod:`pipeline.rig.campaign` the test plan, vendor files and manifest
"""

from pipeline.rig.drives import DriveHistory, DriveSpec, simulate_drives
from pipeline.rig.isolators import IsolatorLaw, static_compression, vertical_force, vertical_tangent
from pipeline.rig.twin import ImpulseForcing, MotorForcing, TwinParams, TwinResult, simulate_twin, static_equilibrium

__all__ = ["DriveHistory", "DriveSpec", "ImpulseForcing", "IsolatorLaw", "MotorForcing", "TwinParams", "TwinResult",
           "simulate_drives", "simulate_twin", "static_compression", "static_equilibrium", "vertical_force", "vertical_tangent"]
