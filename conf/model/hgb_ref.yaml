# The trees' fault locator read against the screen's commissioning reference
# (pipeline.reference.locator.make_hgb_ref): the hgb model's front end maps a test and its
# reference, the trees get [Z_test, Z_test - Z_ref].  Trained on the paired tables
# (`paths=paired`, DVC stage train_reference); scoring needs a reference record beside each test.
# Same hyper-parameters as conf/model/hgb.yaml, as in the commissioning-reference study.
defaults:
  - corner_state: default   # the per-corner state head, shared by every model
  - _self_
name: hgb_ref
estimator:
  _target_: pipeline.reference.locator.make_hgb_ref
  k_features: null        # top-k of the sensitivity ranking; null = all features
  physics: ${model.corner_state.physics}   # the normaliser and mode slots of the state head
  modes: ${model.corner_state.modes}       # (conf/model/corner_state), in front of the classifier too
  contrasts: true         # pipeline.learn.contrasts: corner differences, where uniform nuisances cancel
  # Smaller trees, more rounds: chosen on the nuisance split (pipeline.learn.shift) of the 6 000-run
  # training set, where 31 leaves at 0.1 x 300 scored 0.773 (fit <= 0.55, score >= 0.75) and 0.708
  # (fit <= 0.45, score >= 0.65), these 0.799 and 0.736 (python -m pipeline.bench nuisance-split).
  # On the 24 000 runs with the coast shapes that edge is gone: both 0.926 on the split, and the old
  # trees 0.916 against 0.908 on the wider one, a mean gain (+0.004) under the 0.01 bar (README).
  learning_rate: 0.05
  max_iter: 600
  max_leaf_nodes: 15
  min_samples_leaf: 20
  l2_regularization: 0.0
  max_features: 1.0       # share of the features each split draws from (sklearn's); 1.0 = all
  early_stopping: false   # a fixed number of rounds: the grouped CV scores it, no inner split
  class_weight: balanced
  random_state: ${oc.select:seed,0}
search:
  enabled: false          # grouped CV still scores the configured model
  cv: 4
  scoring: f1_macro
  n_jobs: 1
  grid:
    learning_rate: [0.05, 0.1]
    max_leaf_nodes: [15, 31]
