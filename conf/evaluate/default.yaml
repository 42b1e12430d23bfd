# Evaluation (issue 8): which models, and the rules that make a test unscorable.
models: [svm, mlp, hgb]
max_nan_fraction: 0.5     # tests with more of the model's vibration features NaN (saturated, masked) are not scored
ranked_k: 20              # the "thesis features" SVM: top-k of the sensitivity ranking
static_threshold: 0.10    # TSMM rule: relative static-compression deviation that flags a corner
