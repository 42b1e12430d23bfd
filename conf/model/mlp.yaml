# Small PyTorch MLP fault locator (pipeline.learn.mlp.make_mlp): (physics normalisation) -> select -> TorchMLPClassifier
# (median imputation + standardisation inside, early stopping on a validation split).
name: mlp
estimator:
  _target_: pipeline.learn.mlp.make_mlp
  k_features: null        # top-k of the sensitivity ranking; null = all features
  # pipeline.learn.physics.PhysicsNormaliser in front (mass, temperature, weight taken out): the
  # node of conf/model/hgb.yaml turns it on.  Off: with it this model did not gain on the hold-out
  # (README, issue 8) and lost the smoke run's hotter hold-out.
  physics: null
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
corner_state:             # second head (pipeline.learn.corner_state): Δk per corner -> softer/healthy/stiffer
  regressor: hgb          # ridge, mlp or hgb
  k_features: null
  physics:                # the head gains from the normaliser whatever the classifier does
    alpha_per_c: ${scenarios.temperature.alpha_per_c}
    reference_c: ${scenarios.temperature.reference_c}
    estimate_mass: true
  modes:                  # pipeline.learn.modes.ModeBands, as conf/model/hgb.yaml's (its Δk MAE 3.4 -> 3.1 %)
    max_modes: 4
    min_gap: 0.05
    min_support: 0.1
    baseline: "none"
  contrasts: true         # corner differences (pipeline.learn.contrasts) beside the normalised features
search:
  enabled: false          # grouped CV still scores the configured model
  cv: 4
  scoring: f1_macro
  n_jobs: 1
  grid:
    hidden_sizes: [[64, 32], [128]]
    k_features: [20, null]
