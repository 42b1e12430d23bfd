# screenwatch: the composed configuration of every stage.  `screenwatch <verb> key=value`
# and `dvc exp run -S key=value` override it like any Hydra app.
defaults:
  - paths: default
  - screen: test_screen        # carries its own isolator, exciter and envelope defaults
  - sim: default
  - scenarios: default
  - features: default
  - model: svm
  - train: default
  - ingest: default
  - sensitivity: default
  - evaluate: default
  - campaign: default
  - calibration: default
  - score: default
  - reference: default
  - plot: default
  - executor: local
  - tracking: default
  - override hydra/job_logging: screenwatch
  - _self_

seed: 0
# Values for one option of a group, applied whichever way that option is chosen: DVC trains
# train@mlp and train@hgb by swapping params.yaml's `model`, so `model.x=y` reaches only its svm.
# `dvc exp run -S '+option_overrides.model.hgb.estimator.max_iter=300'` (pipeline.config.apply_option_overrides).
option_overrides: {}
out: null        # `screenwatch simulate out=PATH.parquet`: where the run goes
format: table    # `screenwatch modal format=json`: table | json

hydra:
  job:
    chdir: false                 # paths resolve against the repo root, never the CWD
  run:
    dir: ${paths.root}/outputs/${hydra:job.name}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: ${paths.root}/multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra:job.num}
