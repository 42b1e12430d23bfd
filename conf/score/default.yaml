# Batch scoring (`screenwatch score PATH... [--model URI] [--out DIR]`); keys map 1:1 onto
# pipeline.scoring.config.ScoreConfig.
inputs: []                 # canonical measurements (.parquet), manifests (.yaml/.csv) of vendor files, or folders
model: models:/${tracking.registered_model}@hgb   # the trees' alias (train@hgb sets it); any registry URI, a bundle under models/, or a .joblib file
out_dir: ${paths.reports}/score   # predictions.csv/.parquet, report.md/.html, summary.json, plots/
max_nan_fraction: 0.5      # more model features than this fraction lost -> status unscorable
nan_count: quality         # quality: count features lost to bad data only (saturated/masked/missing, no phase) | all
plots: true                # one PNG per file: true | false | N (first N files)
plot_signal: pitch_R       # PSD drawn beside the class probabilities
workers: 1                 # processes reading + extracting (0: one per CPU)
keep_ingested: false       # keep measurements ingested from manifests under out_dir/ingested/
fail_on_unscorable: true   # unscorable rows make the exit status non-zero (error rows always do)
report: [md, html]
reference: []              # the screen's commissioning tests, for a model read against them (hgb_ref): --reference FILE
check_units: true         # refuse a test that is no running screen in m/s² at its stated rate (1-20 g, vibration at shaft speed)
reference_max_age_days: 365   # flag a test recorded this long after its commissioning record (or before it)
