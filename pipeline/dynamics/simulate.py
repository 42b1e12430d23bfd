"""One simulated run: model + excitation -> canonical measurement."""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
import pandas as pd

from pipeline.dynamics.engines import Response, simulate_exact, simulate_rk4
from pipeline.dynamics.exciters import Excitation
from pipeline.dynamics.matrices import linear_model
from pipeline.dynamics.params import ScreenParams
from pipeline.io.measurement import Measurement
from pipeline.names import CORNERS, RPM_CHANNELS, SENSOR_CHANNELS

OUTPUTS = ("acc", "disp", "vel")


def simulate_response(params: ScreenParams, excitation: Excitation, *, fs: float = 1200.0,
                      engine: str = "exact", nonlinear: bool = False, h: float | None = None) -> Response:
    """Integrate one run over the excitation's envelope.

    The model has the excitation's DOFs (``excitation.dofs``: 4, or 6 with lateral bounce
    and yaw; 6 only with the exact engine).

    Parameters
    ----------
    engine : {"exact", "rk4"}
        ``exact`` for the linear model (fast, exact for the model); ``rk4`` fixed step ``h``.
    nonlinear : bool
        Large-angle kinematics; only with ``engine="rk4"``.
    """
    duration = excitation.envelope.duration
    if engine == "exact":
        if nonlinear:
            raise ValueError("the exact engine is for the linear model; use engine=rk4 with nonlinear=true")
        return simulate_exact(linear_model(params, excitation.dofs), excitation.force, duration, fs)
    if engine == "rk4":
        if excitation.dofs != 4:
            raise ValueError("the rk4 engine integrates the 4-DOF model; sim.dofs=6 needs sim.engine=exact")
        return simulate_rk4([params], [excitation.force], duration, h=h or 1.0 / fs, fs=fs, nonlinear=nonlinear)[0]
    raise ValueError(f"sim.engine must be 'exact' or 'rk4', got {engine!r}")


def response_to_measurement(resp: Response, params: ScreenParams, excitation: Excitation, *, fs: float,
                            outputs: Sequence[str] = ("acc",), meta: dict[str, Any] | None = None) -> Measurement:
    """Pack a response as a canonical measurement (accelerations as the sensor channels)."""
    bad = set(outputs) - set(OUTPUTS)
    if bad:
        raise ValueError(f"unknown outputs {sorted(bad)}; expected a subset of {OUTPUTS}")
    cols: dict[str, np.ndarray] = {}
    for i, ch in enumerate(SENSOR_CHANNELS):
        cols[ch] = resp.acc[:, i]
    for kind, arr in (("disp", resp.disp), ("vel", resp.vel)):
        if kind in outputs:
            for i, ch in enumerate(SENSOR_CHANNELS):
                cols[f"{ch}_{kind}"] = arr[:, i]
    rpm = excitation.rpm(resp.t)
    cols[RPM_CHANNELS[0]] = rpm[0]
    cols[RPM_CHANNELS[1]] = rpm[-1]
    iso = params.isolators
    lm = linear_model(params, excitation.dofs)
    info: dict[str, Any] = {
        "source": "simulated",
        "kind": "operational",
        "screen": params.name,
        "isolators": {c: {"kind": iso.kind[i], "kz": float(iso.kz[i]), "kx": float(iso.kx[i]),
                          "cz": float(iso.cz[i]), "cx": float(iso.cx[i])} for i, c in enumerate(CORNERS)},
        "static_compression_m": lm.static_deflection,
        "exciter": excitation.exciter.kind,
        "dofs": int(excitation.dofs),
        "envelope": {"rpm_op": excitation.envelope.rpm_op, "duration": excitation.envelope.duration,
                     "coastdown": excitation.envelope.coastdown},
        "fault_corner": "none",
        "sensor_family": "model",
    }
    info.update(meta or {})
    return Measurement(data=pd.DataFrame(cols), fs=fs, meta=info)


def simulate_run(params: ScreenParams, excitation: Excitation, *, fs: float = 1200.0, engine: str = "exact",
                 nonlinear: bool = False, h: float | None = None, outputs: Sequence[str] = ("acc",),
                 meta: dict[str, Any] | None = None) -> Measurement:
    """Simulate one run and return it as a canonical measurement."""
    resp = simulate_response(params, excitation, fs=fs, engine=engine, nonlinear=nonlinear, h=h)
    return response_to_measurement(resp, params, excitation, fs=fs, outputs=outputs,
                                   meta={"engine": engine, "nonlinear": bool(nonlinear), **(meta or {})})
