# Every path of the pipeline, in one place, relative to the repository root.
root: ${oc.env:SCREENWATCH_ROOT,.}   # the CLI sets SCREENWATCH_ROOT to the repo root
data: ${.root}/data
sim: ${.data}/sim
raw: ${.data}/raw
measurements: ${.data}/measurements
features: ${.data}/features
models: ${.root}/models
reports: ${.root}/reports
reference: ${.data}/reference   # the commissioning reference runs (pipeline.reference)
paired: ${.data}/paired         # feature tables with each test's reference beside it (ref.<feature>)
