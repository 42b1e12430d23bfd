# Small PyTorch MLP fault locator (pipeline.learn.mlp.make_mlp): physics normalisation -> mode slots ->
# corner contrasts -> select -> TorchMLPClassifier (median imputation + standardisation inside, early
# stopping on a validation split), an ensemble of seeded networks.
defaults:
  - corner_state: default   # the per-corner state head, shared by every model
  - _self_
name: mlp
estimator:
  _target_: pipeline.learn.mlp.make_mlp
  k_features: null        # top-k of the sensitivity ranking; null = all features
  # The trees' front end (conf/model/corner_state's normaliser and mode slots, then the corner
  # contrasts), chosen on the nuisance split inside training (python -m pipeline.bench front-ends):
  # macro-F1 0.72 / 0.65 on the raw features, 0.75 / 0.69 with the normaliser and contrasts,
  # 0.83 / 0.79 with the mode slots too (fit <= 0.55 / score >= 0.75, and 0.45 / 0.65; means of
  # seeds 0-2).  The normaliser alone had not helped (README, issue 8): the contrasts and slots did.
  physics: ${model.corner_state.physics}
  modes: ${model.corner_state.modes}
  contrasts: true
  # Feature-name prefixes the network never sees.  The coast deflection shapes (coast.ods.*) move
  # with rubber temperature and the raw network extrapolated them badly: with them it fell from
  # 0.70 to 0.64 hold-out macro-F1, and to below the majority class on the smoke run's hotter
  # hold-out (README, issue 8).  The trees use them; their corner contrasts (contrast.*) reach
  # this network too, since a uniform shift cancels in them.
  exclude: [coast.ods.]
  hidden_sizes: [64, 32]
  dropout: 0.1
  lr: 0.003
  weight_decay: 0.0001
  max_epochs: 200
  patience: 20
  val_fraction: 0.2
  batch_size: 64
  class_weight: balanced
  random_state: ${oc.select:seed,0}
  device: auto            # cuda when present, else cpu
  n_threads: 1
  # Seeds random_state + 0..4, softmax averaged: one network's split score swung 0.77-0.85 with
  # its seed on this front end, five together scored 0.88 / 0.83.
  n_members: 5
search:
  enabled: false          # grouped CV still scores the configured model
  cv: 4
  scoring: f1_macro
  n_jobs: 1
  grid:
    hidden_sizes: [[64, 32], [128]]
    k_features: [20, null]
