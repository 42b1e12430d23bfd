# Feature sensitivity study (thesis Section 4.3) — knobs of pipeline.sensitivity.run_study.
# Units: dk as a fraction (0.10 = +10 % stiffness); sensitivities per % fault.

# |baseline| <= baseline_atol (feature units) counts as zero: Δ% is NaN with flag
# zero_baseline (never inf); Δf and Δf/|Δk| are still computed.
baseline_atol: 1.0e-12
# A PSD peak whose frequency moved more than this (relative) from the baseline peak is
# not compared (flag peak_misaligned); null disables the check.
peak_align_tol: 0.4
# Eq. 35 over the whole −25…+25 % sweep: add the baseline (Δk = 0, Δf = 0) when the
# sweep has no dk == 0 row.
include_baseline_point: true

# Campaign (Appendix O, Figure 115): statistics over the repetitions of a configuration.
stats: [min, mean, median, max]
# Fewer finite repetitions of a feature than this → NaN (flag too_few_repetitions).
min_repetitions: 3
# Faulty config vs baseline config, estimated stiffness change (Section 4: +10 % old
# Resatecs, −22 % Ø19 coil springs), fault type.
comparisons:
  - {faulty: 1, baseline: 2, dk: 0.10, fault: all, isolator: resatec}
  - {faulty: 3, baseline: 2, dk: 0.10, fault: F2R, isolator: resatec}
  - {faulty: 4, baseline: 5, dk: -0.22, fault: all, isolator: coil}
  - {faulty: 7, baseline: 5, dk: -0.22, fault: F2R, isolator: coil}
# Configurations in the cold-vs-hot tables (Tables 13–15); null = all present.
cold_hot_configs: null

ranking:
  # score = w_mag·pct-rank(Avg|Δ%|) + w_corr·|corr| + w_sens·pct-rank(|Δf|/|Δk| within kind);
  # normalised to sum 1.
  weights: {magnitude: 1.0, correlation: 1.0, sensitivity: 1.0}
  # Which studies' per-feature metrics are ranked.
  sources: [simulation, campaign]

model_ranking:
  label: fault_corner
  group: group          # grouped CV (GroupKFold); falls back to stratified K-fold
  n_splits: 3
  n_repeats: 3          # permutation repeats per fold
  seed: 0
  mi_neighbors: 3
  max_rows: 5000        # seeded subsample of the training table; null = all rows
  scoring: balanced_accuracy

report:
  out_dir: ${paths.reports}/sensitivity
  box_min_features: 4   # thesis: box plots only where a kind has >= 4 features
  top_n: 25             # ranking rows shown in report.md
  mlflow_experiment: sensitivity
