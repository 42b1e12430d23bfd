# Small PyTorch MLP fault locator (pipeline.learn.mlp.make_mlp): (physics normalisation) -> select -> TorchMLPClassifier
# (median imputation + standardisation inside, early stopping on a validation split).
defaults:
  - corner_state: default   # the per-corner state head, shared by every model
  - _self_
name: mlp
estimator:
  _target_: pipeline.learn.mlp.make_mlp
  k_features: null        # top-k of the sensitivity ranking; null = all features
  # pipeline.learn.physics.PhysicsNormaliser in front (mass, temperature, weight taken out): the
  # node of conf/model/corner_state (which HGB's estimator reads) turns it on.  Off: with it this model did not gain on the hold-out
  # (README, issue 8) and lost the smoke run's hotter hold-out.
  physics: null
  # Feature-name prefixes the network never sees.  The coast deflection shapes (coast.ods.*) move
  # with rubber temperature and the network, with no normaliser, extrapolates them badly: with them
  # it fell from 0.70 to 0.64 hold-out macro-F1, and to below the majority class on the smoke
  # run's hotter hold-out (README, issue 8).  The trees use them.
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
search:
  enabled: false          # grouped CV still scores the configured model
  cv: 4
  scoring: f1_macro
  n_jobs: 1
  grid:
    hidden_sizes: [[64, 32], [128]]
    k_features: [20, null]
