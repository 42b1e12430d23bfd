"""The screen model: parameters, M/K/C, exciters, rpm envelopes, engines, modal analysis.

Plain functions over dataclasses and arrays, usable without Hydra::

    from pipeline.dynamics import Isolators, ScreenParams, Envelope, SideMotors, Excitation
    p = ScreenParams(mass=1720, Jy=1698.5, Jx=673.8, a=1.144, b=1.886, c=0.676, w=1.125,
                     isolators=Isolators(kz=330e3, kx=165e3, cz=1650, cx=825))
    modes = modal_analysis(p)
"""

from pipeline.dynamics.engines import Response, linear_recurrence, simulate_exact, simulate_exact_batch, simulate_rk4
from pipeline.dynamics.envelope import Envelope
from pipeline.dynamics.exciters import Drive, Excitation, GearboxExciter, SideMotors, TopMotors
from pipeline.dynamics.matrices import LinearModel, linear_model
from pipeline.dynamics.modal import Mode, format_modes, hammer_pulse, impulse_response, modal_analysis
from pipeline.dynamics.params import DOFS, Isolators, ScreenParams
from pipeline.dynamics.simulate import simulate_response, simulate_run

__all__ = [
    "DOFS", "Drive", "Envelope", "Excitation", "GearboxExciter", "Isolators", "LinearModel", "Mode",
    "Response", "ScreenParams", "SideMotors", "TopMotors", "format_modes", "hammer_pulse",
    "impulse_response", "linear_model", "linear_recurrence", "modal_analysis", "simulate_exact",
    "simulate_exact_batch", "simulate_response", "simulate_rk4", "simulate_run",
]
