"""Turn a RunSpec into model objects, a simulated measurement and its features."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from pipeline.dynamics.config import excitation_from_cfg, isolators_from_cfg, screen_from_cfg
from pipeline.dynamics.contact import simulate_contact, softplus_laws
from pipeline.dynamics.engines import simulate_exact
from pipeline.dynamics.exciters import Excitation
from pipeline.dynamics.matrices import linear_model
from pipeline.dynamics.params import ScreenParams
from pipeline.dynamics.simulate import response_to_measurement
from pipeline.io.measurement import Measurement
from pipeline.names import CORNERS, RESATEC_LAWS, SENSOR_CHANNELS
from pipeline.scenarios.spec import RunSpec
from pipeline.scenarios.temperature import stiffness_factor


@dataclass(frozen=True)
class SimContext:
    """What every run of a sweep shares: the base config and the isolator presets.

    Plain data (dicts), so it pickles to process-pool and Dask workers.
    """

    base: dict            # composed config: screen, exciter, envelope, sim
    presets: dict         # preset name -> {"screen": node or None, "isolator": node}
    scenarios: dict       # the scenarios node (temperature model)
    features: dict | None = None   # features node; None = keep waveforms only


def realise(spec: RunSpec, ctx: SimContext) -> tuple[ScreenParams, Excitation]:
    """Screen parameters and excitation of one run, nuisances applied."""
    if spec.preset not in ctx.presets:
        raise ValueError(f"run {spec.run_id}: no isolator preset {spec.preset!r}")
    preset = ctx.presets[spec.preset]
    base = dict(ctx.base, isolator=preset["isolator"], screen=preset.get("screen") or ctx.base["screen"])
    params = screen_from_cfg(base)
    iso = isolators_from_cfg(preset["isolator"])
    temp = ctx.scenarios["temperature"]
    ref = float(temp["reference_c"])
    kt = np.array([stiffness_factor(k, spec.iso_temp_c, temp["alpha_per_c"], ref) for k in iso.kind])
    ct = np.array([stiffness_factor(k, spec.iso_temp_c, temp["damping_alpha_per_c"], ref) for k in iso.kind])
    healthy = 1.0 + np.asarray(spec.scatter)
    iso = iso.scaled(kz=healthy * kt * (1.0 + np.asarray(spec.dk)),
                     kx=healthy * kt * (1.0 + np.asarray(spec.dkx)), c=ct)
    params = params.with_isolators(iso)
    if spec.mass_change or spec.cg_shift_x or spec.cg_shift_z:
        params = params.with_mass_change(spec.mass_change, (spec.cg_shift_x, spec.cg_shift_z))
    params = params.validate()

    ex = excitation_from_cfg(base)
    env = ex.envelope
    dT = spec.motor_temp_c - ref
    env = replace(env, rpm_op=env.rpm_op * spec.speed_factor, coastdown=spec.coastdown,
                  t_down=env.t_down * (1.0 + float(temp["coastdown_gamma_per_c"]) * dT),
                  t_up=env.t_up * (1.0 - float(temp["rampup_gamma_per_c"]) * dT)).validate()
    exciter = replace(ex.exciter, weight_setting=float(np.clip(spec.weight_setting, 1e-3, 1.0)))
    n = exciter.n_drives
    drives = ex._drives()
    if n >= 2:
        drives = (drives[0], replace(drives[1], speed_factor=drives[1].speed_factor * (1.0 + spec.speed_mismatch),
                                     phase_deg=drives[1].phase_deg + spec.phase_mismatch_deg), *drives[2:])
    offsets, rpm = motor_desync(spec, ctx.scenarios)
    if rpm > 0:
        drives = tuple(replace(d, desync_deg=o, desync_rpm=rpm) for d, o in zip(drives, offsets))
    return params, Excitation(exciter=exciter, envelope=env, drives=drives, dofs=spec.dofs).validate()


def motor_desync(spec: RunSpec, sc: Mapping[str, Any]) -> tuple[tuple[float, float], float]:
    """Standstill phase offsets of the two motors (degrees) and the speed they lock in step at (rpm).

    Drawn from the run's own seed on a separate stream, so switching the nuisance on leaves
    every other draw of the scenario set (and the hold-out) as it was.  ``(0, 0), 0`` when
    ``scenarios.nuisance.motor_desync`` is absent or disabled.
    """
    node = (sc.get("nuisance") or {}).get("motor_desync") or {}
    if not node.get("enabled", False):
        return (0.0, 0.0), 0.0
    lo, hi = float(node["deg"]["min"]), float(node["deg"]["max"])
    rng = np.random.default_rng([int(spec.seed), 0x5EED])
    a, b = rng.uniform(lo, hi, 2)
    return (float(a), float(b)), float(node["rpm"])


def softplus_kinds(spec: RunSpec, ctx: SimContext) -> tuple[str, ...]:
    """Isolator kinds of this run that follow the rig's softplus law (``scenarios.resatec_law``).

    A sweep-wide model setting like the temperature model, so it is read from the shared
    ``scenarios`` node rather than drawn into the RunSpec; absent means ``linear``.  The
    sensitivity grid is the thesis's linear model and never uses it.
    """
    law = str(ctx.scenarios.get("resatec_law", "linear"))
    if law not in RESATEC_LAWS:
        raise ValueError(f"scenarios.resatec_law must be one of {list(RESATEC_LAWS)}, got {law!r}")
    return ("resatec",) if law == "softplus" and spec.dataset != "sensitivity" else ()


def static_compression(model, softplus: tuple[str, ...]) -> dict[str, float]:
    """Static compression per corner, m: the linear model's, or a softplus corner's own."""
    out = dict(model.static_deflection)
    if softplus:
        laws = softplus_laws(model, softplus)
        out.update({c: float(laws[i, 3]) for i, c in enumerate(CORNERS) if laws[i, 0] > 0})
    return out


def _simulate(spec: RunSpec, ctx: SimContext):
    params, excitation = realise(spec, ctx)
    fs = float(ctx.base["sim"]["fs"])
    model = linear_model(params, excitation.dofs)
    lifted = None
    soft = softplus_kinds(spec, ctx)
    if spec.lift_off or soft:
        resp, lifted = simulate_contact(model, excitation.force, excitation.envelope.duration, fs, outputs=("acc",),
                                        kinds=spec.lift_off.split(",") if spec.lift_off else (), softplus=soft)
    else:
        resp = simulate_exact(model, excitation.force, excitation.envelope.duration, fs, outputs=("acc",))
    if spec.noise_rms > 0:
        rng = np.random.default_rng(spec.seed)
        noise = rng.standard_normal(resp.acc.shape, dtype=np.float32)   # float32 halves the cost
        resp.acc = resp.acc + spec.noise_rms * noise
    return params, excitation, model, resp, fs, lifted


def _labels(spec: RunSpec) -> dict[str, Any]:
    return {"fault_corner": spec.fault_corner, **{f"dk_{c}": float(v) for c, v in zip(CORNERS, spec.dk)}}


def _measurement(spec, params, excitation, resp, fs, soft: tuple[str, ...] = ()) -> Measurement:
    labels = _labels(spec)
    return response_to_measurement(resp, params, excitation, fs=fs, outputs=("acc",),
                                   meta={"run_id": spec.run_id, "dataset": spec.dataset, "preset": spec.preset,
                                         "sensor_family": spec.sensor_family, "labels": labels,
                                         "engine": "contact" if spec.lift_off or soft else "exact",
                                         # only when set: the waveforms of the linear law stay as they were
                                         **({"resatec_law": "softplus"} if soft else {}),
                                         "lift_off": spec.lift_off, **labels})


def simulate_spec(spec: RunSpec, ctx: SimContext) -> Measurement:
    """The run as a canonical measurement, sensor noise added (seeded by the spec)."""
    params, excitation, _, resp, fs, _ = _simulate(spec, ctx)
    return _measurement(spec, params, excitation, resp, fs, softplus_kinds(spec, ctx))


def run_chunk(specs: list[RunSpec], ctx: SimContext, waveform_dir: str | None = None,
              keep_waveforms: frozenset[str] = frozenset()) -> list[dict[str, Any]]:
    """Simulate a chunk of runs; return one record per run (labels, nuisances, features).

    Features are computed in the same pass from the arrays, so a large set never needs its
    waveforms on disk; only the runs in ``keep_waveforms`` are written as measurements.
    A run that fails is recorded with its error instead of features; the chunk goes on.
    Module-level so process pools and Dask can ship it to workers.
    """
    from threadpoolctl import threadpool_limits

    from pipeline.features.config import FeatureConfig

    fcfg = FeatureConfig.from_dict(ctx.features) if ctx.features is not None else None
    # One BLAS thread per worker: the matrices are small and the executor already uses every core.
    with threadpool_limits(1):
        return [_run_one(spec, ctx, fcfg, waveform_dir, keep_waveforms) for spec in specs]


def _run_one(spec: RunSpec, ctx: SimContext, fcfg, waveform_dir: str | None,
             keep_waveforms: frozenset[str]) -> dict[str, Any]:
    from pipeline.features.extract import features_from_arrays
    from pipeline.io.measurement import write_measurement

    row: dict[str, Any] = spec.row()
    (row["desync_deg_L"], row["desync_deg_R"]), row["desync_rpm"] = motor_desync(spec, ctx.scenarios)
    try:
        params, excitation, model, resp, fs, lifted = _simulate(spec, ctx)
        soft = softplus_kinds(spec, ctx)
        row.update({f"static_compression_{c}": v for c, v in static_compression(model, soft).items()})
        # seconds each corner spent off its mount (0 for the linear model): how far the run left it
        row.update({f"lifted_s_{c}": float(lifted[:, i].sum() / fs) if lifted is not None else 0.0
                    for i, c in enumerate(CORNERS)})
        row["waveform"] = ""
        if waveform_dir is not None and spec.run_id in keep_waveforms:
            write_measurement(_measurement(spec, params, excitation, resp, fs, soft),
                              Path(waveform_dir) / f"{spec.run_id}.parquet")
            row["waveform"] = f"{spec.run_id}.parquet"
        if fcfg is not None:
            channels = {c: resp.acc[:, i] for i, c in enumerate(SENSOR_CHANNELS)}
            rpm = excitation.rpm(resp.t)
            channels["rpm_L"], channels["rpm_R"] = rpm[0], rpm[-1]
            row.update(features_from_arrays(channels, fs, fcfg).values)
        row["error"] = ""
    except Exception as exc:  # noqa: BLE001 - one bad run must not sink the sweep; it is recorded
        row["error"] = f"{type(exc).__name__}: {exc}"
    return row
