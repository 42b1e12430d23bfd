"""The simulated commissioning record: one reference run per scenario.

A reference shares its scenario's mounts (isolator preset, healthy corner scatter, weight
setting, sensor family) and nothing it could not have shared at commissioning: it has no
fault, a clean screen (no build-up, no CG shift), isolators and motors at the commissioning
temperature, and its own speed, motor phase, noise level and seed.

Its mounts are not quite the test's, though: real mounts settle, take a compression set and age
between commissioning and a test, each corner by its own amount.  The reference-ageing study
(:mod:`pipeline.bench.reference_ageing`) found a locator trained on exact records loses its gain
from 2 % of such drift, so each scenario's record may carry one: ``sigma`` drawn per scenario,
each corner's drift ``N(0, sigma)``, added to the record's healthy scatter.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np

from pipeline.scenarios import sample_runs
from pipeline.scenarios.sampler import holdout_config
from pipeline.scenarios.spec import RunSpec

DATASETS = ("training", "holdout")


def scenario_config(sc: Mapping, dataset: str) -> Mapping:
    """The ``scenarios`` node that draws ``dataset`` (the hold-out has its own ranges)."""
    if dataset not in DATASETS:
        raise ValueError(f"reference.datasets: unknown dataset {dataset!r}; expected one of {list(DATASETS)}")
    return sc if dataset == "training" else holdout_config(sc)


def reference_specs(sc: Mapping, dataset: str = "training", seed: int = 20261218,
                    commissioning_c: tuple[float, float] = (10.0, 25.0),
                    drift: tuple[float, float] = (0.0, 0.0)) -> list[RunSpec]:
    """One reference run per scenario of ``dataset``, in scenario order.

    Parameters
    ----------
    sc : mapping
        The ``scenarios`` node.
    dataset : {"training", "holdout"}
        Whose scenarios; the reference keeps that label and the scenario's ``group``, so
        (``dataset``, ``group``) pairs a test with its reference.
    seed : int
        Seed of the references' own draws (the hold-out's: ``(seed, 1)``).
    commissioning_c : (float, float)
        Range of the isolator and motor temperatures at commissioning, degC.
    drift : (float, float)
        Range of each scenario's mount drift since commissioning: ``sigma ~ U(min, max)``, each
        corner's drift ``N(0, sigma)`` (a fraction of its stiffness, vertical and horizontal
        alike).  Drawn apart from the other draws, so ``(0, 0)`` gives the exact record.

    Returns
    -------
    list of RunSpec
        ``run_id`` ``reference-<dataset>-<group>``, ``repeat`` 0.
    """
    node = scenario_config(sc, dataset)
    nz = node["nuisance"]
    rng = np.random.default_rng(seed if dataset == "training" else [seed, 1])
    first: dict = {}
    for s in sample_runs(node, dataset):
        first.setdefault(s.group, s)
    lo, hi = (float(v) for v in commissioning_c)
    if not lo <= hi:
        raise ValueError(f"reference.commissioning_c: min {lo} is above max {hi}")
    d_lo, d_hi = (float(v) for v in drift)
    if not 0.0 <= d_lo <= d_hi:
        raise ValueError(f"reference.drift.{dataset}: expected 0 <= min <= max, got min {d_lo}, max {d_hi}")
    # its own stream, so a drift range leaves every other draw of the record as it was
    drift_rng = np.random.default_rng([seed, 2 if dataset == "training" else 3])

    def u(key: str, sub: str) -> float:
        r = nz[key][sub]
        return float(rng.uniform(float(r["min"]), float(r["max"])))

    out = []
    for g, s in sorted(first.items()):
        level = u("noise", "level")
        drift_k = drift_rng.uniform(d_lo, d_hi) * drift_rng.standard_normal(4)
        out.append(dataclasses.replace(
            s, run_id=f"reference-{dataset}-{g:06d}", repeat=0, seed=int(rng.integers(2**31 - 1)),
            scatter=tuple(float(a + b) for a, b in zip(s.scatter, drift_k)),
            fault_corner="none", dk=(0.0,) * 4, dkx=(0.0,) * 4, mass_change=0.0, cg_shift_x=0.0, cg_shift_z=0.0,
            iso_temp_c=float(rng.uniform(lo, hi)), motor_temp_c=float(rng.uniform(lo, hi)),
            speed_factor=u("speed", "factor"), phase_mismatch_deg=u("motor_phase", "deg"),
            noise_rms=float(level * node["sensor_noise_rms"].get(s.sensor_family, 0.0))))
    return out
