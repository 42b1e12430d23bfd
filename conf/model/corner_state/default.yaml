# Second head of every fault locator (pipeline.learn.corner_state.CornerStateModel): Δk per corner
# -> softer / healthy / stiffer.  One node for all three models (each lists it in its `defaults`):
# the head does not depend on the classifier in front of it.
regressor: hgb            # ridge, mlp or hgb
band: 0.05                # |Δk/k| inside it reads healthy (softer / healthy / stiffer)
k_features: null          # top-k of the sensitivity ranking; null = all features
physics:                  # pipeline.learn.physics.PhysicsNormaliser: mass, temperature, weight taken out
  alpha_per_c: ${scenarios.temperature.alpha_per_c}
  reference_c: ${scenarios.temperature.reference_c}
  estimate_mass: true
modes:                    # pipeline.learn.modes.ModeBands: peakN re-slotted by the mode it lies at
  max_modes: 4            # per isolator type and signal family
  min_gap: 0.05           # normalised log f, ~5 % in frequency
  min_support: 0.1        # fraction of the healthy training runs that show the mode
  baseline: "none"        # the label whose runs define the modes
contrasts: true           # pipeline.learn.contrasts: corner differences, where uniform nuisances cancel
