# A few minutes end to end (CI's smoke run): one isolator type, larger faults, small grids.
# The smoke check is that the pipeline's pieces fit and the models learn something, not the
# accuracy figures (those come from the default scenarios).
defaults:
  - default
  - _self_
n_runs: 300
repeats: 2
presets: [calibrated6/config9_cold]   # the default model form (6-DOF), one isolator type
waveform_sample: 2
chunk_size: 20
fault:
  size: {min: 0.15, max: 0.30}
holdout:
  n_runs: 90
sensitivity:
  presets: [rubber_new]
  dk: [-0.2, -0.1, 0.1, 0.2]
  sweeps: [all, F2R]
