# Evaluation (issue 8): which models, and the rules that make a test unscorable.
models: [svm, mlp, hgb, hgb_ref]   # hgb_ref scores the paired tables (data/paired)
max_nan_fraction: 0.5     # tests with more of the model's vibration features NaN (saturated, masked) are not scored
ranked_k: 20              # the "thesis features" SVM: top-k of the sensitivity ranking
static_threshold: 0.10    # TSMM rule: relative static-compression deviation that flags a corner
# Where the hold-out's errors lie: accuracy per bin of the fault size (max |dk| over the corners,
# fraction; faulty tests only) and of the two nuisances the hold-out pushes beyond training.
breakdown:
  fault_size: ${train.fault_size_bins}          # the grouped CV's bins (conf/train)
  mass_change: [0.15, 0.20, 0.25]               # scenarios.holdout.nuisance.mass
  iso_temp_c: [40.0, 47.5, 55.0]                # scenarios.holdout.nuisance.isolator_temperature
# The hold-out macro-F1's bootstrap interval: whole scenarios resampled, as their repeats share
# the fault and the slow nuisances (pipeline.stages.evaluate.grouped_interval).
interval:
  confidence: 0.95
  n_resamples: 2000
  seed: 0
