"""Fault and nuisance grids and samplers for simulated datasets.

A scenario is data (:class:`RunSpec`); turning one into a simulated measurement is
:func:`pipeline.scenarios.realise.simulate_spec`.  Nothing here runs in parallel:
:mod:`pipeline.executors` maps chunks of specs over workers.
"""

from pipeline.scenarios.grid import sensitivity_grid
from pipeline.scenarios.sampler import sample_runs
from pipeline.scenarios.spec import RunSpec
from pipeline.scenarios.validate import validate_scenarios

__all__ = ["RunSpec", "sample_runs", "sensitivity_grid", "validate_scenarios"]
