# @package _global_
# The whole pipeline in a few minutes: `dvc exp run -S +experiment=smoke` or
# `screenwatch pipeline +experiment=smoke`.  CI runs it and checks the outputs make sense.
defaults:
  - override /scenarios: smoke
  - override /campaign: small

envelope:                  # a short start-run-stop: 40 s instead of 110 s
  t_stat: 2.0
  t_up: 4.0
  t_down: 12.0
  duration: 40.0

model:
  search:
    enabled: false

option_overrides:          # train@hgb: a quarter of the rounds at twice the rate (its 600 took
  model:                   # 100 of the smoke run's 300 s)
    hgb:
      estimator: {learning_rate: 0.1, max_iter: 150}
    hgb_ref:               # the same trees, read against the commissioning reference
      estimator: {learning_rate: 0.1, max_iter: 150}
    mlp:                   # two seeds instead of five: the ensemble still averages, at 2/5 of the cost
      estimator: {n_members: 2}
    svm:                   # no search here, so the features the full search picks: all of them
      estimator: {k_features: null}   # (top-20: 0.19 on the rubber-only smoke hold-out, all: 0.31)
