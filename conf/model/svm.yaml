# SVM fault locator (pipeline.learn.svm.make_svm): physics normalisation -> mode slots -> corner
# contrasts -> select -> impute(median) -> scale -> calibrated SVC.
# Build with pipeline.learn.train.from_config(cfg.model, ranking=...) or
# hydra.utils.instantiate(cfg.model.estimator, ranking=..., _convert_="all").
defaults:
  - corner_state: default   # the per-corner state head, shared by every model
  - _self_
name: svm
# Rows the grid search and the CV metrics run on (whole scenarios drawn at random,
# pipeline.learn.train.grouped_subsample): the SVC's fit grows as the square of the rows, and
# 18 grid points x 4 folds on 12 000 rows would take about an hour.  The chosen parameters are
# then refitted on all the training rows (max_train_rows: null), a few minutes: with the same
# parameters, all of the nuisance split's fit rows against 6 000 of them gave 0.609 -> 0.703 and,
# on the wider split, 0.606 -> 0.634 (README, issue 8).  The state head gets all rows.
max_search_rows: 6000
max_train_rows: null
estimator:
  _target_: pipeline.learn.svm.make_svm
  k_features: 20          # top-k of the sensitivity ranking; null = all features
  C: 10.0
  gamma: scale
  kernel: rbf
  class_weight: balanced
  calibration_method: temperature   # one multiclass temperature; or sigmoid, isotonic
  calibration_cv: 3
  random_state: ${oc.select:seed,0}
  scaler: standard        # or quantile (a normal-output quantile map, for heavy tails)
  # The trees' front end (conf/model/corner_state's normaliser and mode slots, then the corner
  # contrasts, all kept on top of the k_features), chosen on the nuisance split inside training
  # (python -m pipeline.bench front-ends): macro-F1 0.47 / 0.50 on the raw features, 0.54 / 0.58 with
  # the normaliser and contrasts, 0.59 / 0.59 with the mode slots too (fit <= 0.55 / score >= 0.75,
  # and 0.45 / 0.65).  The normaliser alone had not helped (README, issue 8).
  physics: ${model.corner_state.physics}
  modes: ${model.corner_state.modes}
  contrasts: true
search:
  enabled: true
  cv: 4                   # grouped (StratifiedGroupKFold on the `group` column)
  scoring: f1_macro
  n_jobs: 1
  grid:                   # short names, mapped onto pipeline keys by svm.expand_grid
    C: [1.0, 10.0, 100.0]
    gamma: [scale, 0.01]
    k_features: [10, 20, null]
