# `screenwatch plot-features plot.inputs=[a.parquet,...]`: one feature PNG per measurement.
inputs: []
out_dir: ${paths.reports}/features
