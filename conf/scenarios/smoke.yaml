# A few minutes end to end: small grids on a short envelope (used by CI's smoke run).
defaults:
  - default
  - _self_
n_runs: 240
repeats: 2
waveform_sample: 2
chunk_size: 20
holdout:
  n_runs: 60
sensitivity:
  presets: [rubber_new]
  dk: [-0.2, -0.1, 0.1, 0.2]
  sweeps: [all, F2R]
