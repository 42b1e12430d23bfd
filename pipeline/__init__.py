"""screenwatch: condition monitoring of vibrating-screen isolators.

The import package is ``pipeline``; the distribution and CLI are ``screenwatch``.
Subpackages, one concern each:

- ``dynamics``    screen parameters, M/K/C, exciters, rpm envelopes, engines, modal analysis
- ``scenarios``   fault/nuisance grids and samplers for simulated datasets
- ``rig``         virtual test rig writing vendor files for configurations 1-9
- ``io``          vendor-file readers, conditioning, the canonical measurement
- ``features``    PSD peaks, rigid-body motions, orbits, EMA
- ``sensitivity`` Avg|Δ%|, correlation, sensitivity ratio, bins, rankings
- ``learn``       classifiers, evaluation, MLflow logging and registry
- ``stages``      one thin module per DVC stage
"""

__version__ = "0.1.0"
