# The screenwatch pipeline.  Each stage is one `python -m pipeline.stages <stage>` reading the
# composed params.yaml (what `dvc exp run -S key=value` writes from conf/); `params` lists the
# config nodes the stage reads, so changing one reruns exactly the stages that read it.  The
# stages enter there, not through `screenwatch`, so that an edit to the CLI reruns nothing.
stages:
  simulate:
    cmd: python -m pipeline.stages simulate-dataset --params params.yaml
    deps:
      - pipeline/dynamics
      - pipeline/scenarios
      - pipeline/features
      - pipeline/rig/isolators.py   # the contact laws (pipeline/dynamics/contact.py)
      - pipeline/io/phases.py       # the phase split behind each run's features
      - pipeline/stages/simulate_dataset.py
      - pipeline/presets.py
      - conf/isolator
      - conf/screen
      - pipeline/__init__.py   # from here on: what else the stage runs (tests/test_dvc_deps.py)
      - pipeline/stages/__main__.py
      - pipeline/params.py
      - pipeline/config.py
      - pipeline/paths.py
      - pipeline/names.py
      - pipeline/stages/__init__.py
      - pipeline/executors.py
      - pipeline/io/__init__.py
      - pipeline/io/atomic.py
      - pipeline/io/measurement.py
      - pipeline/rig/__init__.py
      - pipeline/rig/drives.py
      - pipeline/rig/twin.py
    params:
      - screen
      - isolator
      - exciter
      - envelope
      - sim
      - scenarios
      - features
    outs:
      - data/sim

  simulate_reference:
    # the commissioning record: one healthy, clean, cool run per training and hold-out scenario
    cmd: python -m pipeline.stages simulate-reference --params params.yaml
    deps:
      - pipeline/dynamics
      - pipeline/scenarios
      - pipeline/features
      - pipeline/rig/isolators.py   # the contact laws (pipeline/dynamics/contact.py)
      - pipeline/stages/simulate_reference.py
      - pipeline/stages/features.py      # sim_table: the runs laid out as the tests are, with what it imports:
      - pipeline/io
      - pipeline/learn/__init__.py
      - pipeline/learn/features.py
      - pipeline/learn/inputs.py
      - pipeline/reference/__init__.py
      - pipeline/reference/runs.py
      - pipeline/presets.py
      - conf/isolator
      - conf/screen
      - pipeline/__init__.py   # from here on: what else the stage runs (tests/test_dvc_deps.py)
      - pipeline/stages/__main__.py
      - pipeline/params.py
      - pipeline/config.py
      - pipeline/paths.py
      - pipeline/names.py
      - pipeline/stages/__init__.py
      - pipeline/executors.py
      - pipeline/rig/__init__.py
      - pipeline/rig/drives.py
      - pipeline/rig/twin.py
    params:
      - reference.seed
      - reference.commissioning_c
      - reference.datasets
      - reference.drift
      - screen
      - isolator
      - exciter
      - envelope
      - sim
      - scenarios
      - features
    outs:
      - data/reference

  campaign:
    cmd: python -m pipeline.stages campaign --params params.yaml
    deps:
      - pipeline/rig
      - pipeline/dynamics          # the rig's twin is built on its engines, kinematics, modal analysis and params
      - pipeline/io/catman.py
      - pipeline/io/ifm.py
      - pipeline/io/timestamps.py   # the IFM start header's reading
      - pipeline/stages/campaign.py
      - conf/campaign/calibrated_twin.yaml
      - conf/isolator
      - pipeline/__init__.py   # from here on: what else the stage runs (tests/test_dvc_deps.py)
      - pipeline/stages/__main__.py
      - pipeline/params.py
      - pipeline/config.py
      - pipeline/paths.py
      - pipeline/names.py
      - pipeline/stages/__init__.py
      - pipeline/io/__init__.py
      - pipeline/io/atomic.py
      - pipeline/io/measurement.py
      - pipeline/io/errors.py
    params:
      - screen
      - exciter                    # the rig's motors (pipeline/rig/campaign.py)
      - campaign
    outs:
      - data/raw

  ingest:
    cmd: python -m pipeline.stages ingest --params params.yaml
    deps:
      - data/raw
      - pipeline/io
      - pipeline/stages/ingest.py
      - pipeline/__init__.py   # from here on: what else the stage runs (tests/test_dvc_deps.py)
      - pipeline/stages/__main__.py
      - pipeline/params.py
      - pipeline/config.py
      - pipeline/paths.py
      - pipeline/names.py
      - pipeline/stages/__init__.py
    params:
      - ingest
    outs:
      - data/measurements

  features:
    cmd: python -m pipeline.stages features --params params.yaml
    deps:
      - data/sim
      - data/measurements
      - pipeline/features
      - pipeline/io                # the canonical measurement reader and the phase split
      - pipeline/learn/inputs.py
      - pipeline/learn/features.py # nan_share: the mostly-NaN campaign rows
      - pipeline/stages/features.py
      - pipeline/presets.py        # load_presets: each preset's isolator kind ...
      - conf/screen                # ... read from these
      - conf/isolator
      - pipeline/__init__.py   # from here on: what else the stage runs (tests/test_dvc_deps.py)
      - pipeline/stages/__main__.py
      - pipeline/params.py
      - pipeline/config.py
      - pipeline/paths.py
      - pipeline/names.py
      - pipeline/stages/__init__.py
      - pipeline/learn/__init__.py
    params:
      - features
    outs:
      - data/features

  pair_reference:
    # each simulated test beside its scenario's reference run, each campaign test beside its
    # isolator kind's commissioning record (reference.campaign), as ref.<feature> columns
    cmd: python -m pipeline.stages pair-reference --params params.yaml
    deps:
      - data/features/sim.parquet
      - data/features/campaign.parquet
      - data/reference
      - pipeline/stages/pair_reference.py
      - pipeline/reference/__init__.py
      - pipeline/reference/pairing.py
      - pipeline/learn/__init__.py
      - pipeline/learn/features.py
      - pipeline/__init__.py   # from here on: what else the stage runs (tests/test_dvc_deps.py)
      - pipeline/stages/__main__.py
      - pipeline/params.py
      - pipeline/config.py
      - pipeline/paths.py
      - pipeline/names.py
      - pipeline/stages/__init__.py
      - pipeline/io/__init__.py
      - pipeline/io/atomic.py
      - pipeline/io/measurement.py
    params:
      - reference.datasets
      - reference.campaign
    outs:
      - data/paired

  sensitivity:
    cmd: python -m pipeline.stages sensitivity --params params.yaml
    deps:
      - data/features
      - pipeline/sensitivity
      - pipeline/stages/sensitivity.py
      - pipeline/__init__.py   # from here on: what else the stage runs (tests/test_dvc_deps.py)
      - pipeline/stages/__main__.py
      - pipeline/params.py
      - pipeline/config.py
      - pipeline/paths.py
      - pipeline/names.py
      - pipeline/stages/__init__.py
      - pipeline/io/__init__.py
      - pipeline/io/atomic.py
      - pipeline/io/measurement.py
      - pipeline/plotting.py
    params:
      - sensitivity
    outs:
      - reports/sensitivity:
          cache: false

  train:
    foreach: [svm, mlp, hgb]
    do:
      cmd: python -m pipeline.stages train --params params.yaml model=${item}
      deps:
        # what training reads (pipeline.stages.train): the simulated table and the ranking, not
        # the campaign's features, so a re-ingested campaign reruns evaluate and not the trains
        - data/features/sim.parquet
        - reports/sensitivity/feature_selection.csv
        - conf/model/${item}.yaml
        - conf/model/corner_state  # the per-corner state head every model includes
        - pipeline/learn
        - pipeline/scenarios   # temperature.py: the physics normaliser's elastomer model
        - pipeline/features    # bands.py: the mode slots' gap clustering (the __init__ runs the rest)
        - pipeline/stages/train.py
        - pipeline/params.py       # the model=<item> swap (load_params)
        - pipeline/config.py       # option_overrides, applied on the swapped model
        - pipeline/__init__.py   # from here on: what else the stage runs (tests/test_dvc_deps.py)
        - pipeline/stages/__main__.py
        - pipeline/paths.py
        - pipeline/names.py
        - pipeline/stages/__init__.py
        - pipeline/io/__init__.py
        - pipeline/io/atomic.py
        - pipeline/io/measurement.py
        - pipeline/io/phases.py
        - pipeline/plotting.py
      params:
        # `model` for all three, not only the SVM that params.yaml holds by default: under
        # `-S model=mlp -S model.x=y` the swap reads params.yaml's model for train@mlp.
        - model
        - option_overrides
        - train
        - scenarios.nuisance
        - scenarios.temperature    # the state head's elastomer model (conf/model/corner_state)
        - features                 # meta.json's feature_config, the recipe scoring extracts by
        - seed
      outs:
        - models/${item}
      metrics:
        - reports/metrics/train_${item}.json:
            cache: false

  train_reference:
    # the trees read against the commissioning reference (conf/model/hgb_ref.yaml): the train
    # stage itself, on the paired tables
    cmd: python -m pipeline.stages train --params params.yaml model=hgb_ref paths=paired
    deps:
      - data/paired/sim.parquet   # the training rows beside their reference runs
      - reports/sensitivity/feature_selection.csv
      - conf/model/hgb_ref.yaml
      - conf/paths/paired.yaml     # paths=paired: the feature tables read from data/paired
      - pipeline/reference/__init__.py
      - pipeline/reference/locator.py
      - pipeline/reference/pairing.py
      - conf/model/corner_state  # the per-corner state head every model includes
      - pipeline/learn
      - pipeline/scenarios   # temperature.py: the physics normaliser's elastomer model
      - pipeline/features    # bands.py: the mode slots' gap clustering (the __init__ runs the rest)
      - pipeline/stages/train.py
      - pipeline/params.py       # the model=<item> swap (load_params)
      - pipeline/config.py       # option_overrides, applied on the swapped model
      - pipeline/__init__.py   # from here on: what else the stage runs (tests/test_dvc_deps.py)
      - pipeline/stages/__main__.py
      - pipeline/paths.py
      - pipeline/names.py
      - pipeline/stages/__init__.py
      - pipeline/io/__init__.py
      - pipeline/io/atomic.py
      - pipeline/io/measurement.py
      - pipeline/io/phases.py
      - pipeline/plotting.py
    params:
      # as train's: the swap composes conf/model/hgb_ref.yaml over params.yaml's `model`
      - model
      - option_overrides
      - train
      - scenarios.nuisance
      - scenarios.temperature    # the state head's elastomer model (conf/model/corner_state)
      - features                 # meta.json's feature_config, the recipe scoring extracts by
      - seed
    outs:
      - models/hgb_ref
    metrics:
      - reports/metrics/train_hgb_ref.json:
          cache: false

  evaluate:
    cmd: python -m pipeline.stages evaluate --params params.yaml
    deps:
      - models/svm
      - models/mlp
      - models/hgb
      - models/hgb_ref
      - data/paired                # the reference model scores the paired tables
      - data/features
      - reports/sensitivity        # the ranked-features SVM baseline
      - pipeline/stages/evaluate.py
      - pipeline/stages/train.py   # training_rows, load_ranking
      - pipeline/learn
      - pipeline/reference/__init__.py
      - pipeline/reference/locator.py
      - pipeline/reference/pairing.py
      - pipeline/scenarios
      - pipeline/features
      - pipeline/__init__.py   # from here on: what else the stage runs (tests/test_dvc_deps.py)
      - pipeline/stages/__main__.py
      - pipeline/params.py
      - pipeline/config.py
      - pipeline/paths.py
      - pipeline/names.py
      - pipeline/stages/__init__.py
      - pipeline/io/__init__.py
      - pipeline/io/atomic.py
      - pipeline/io/measurement.py
      - pipeline/io/phases.py
      - pipeline/plotting.py
    params:
      - evaluate
    metrics:
      - reports/metrics/summary.json:
          cache: false
      - reports/metrics/svm.json:
          cache: false
      - reports/metrics/mlp.json:
          cache: false
      - reports/metrics/hgb.json:
          cache: false
      - reports/metrics/hgb_ref.json:
          cache: false
      - reports/metrics/baselines.json:
          cache: false
    plots:
      - reports/metrics/svm_holdout_confusion.png:
          cache: false
      - reports/metrics/mlp_holdout_confusion.png:
          cache: false
      - reports/metrics/hgb_holdout_confusion.png:
          cache: false
      - reports/metrics/hgb_ref_holdout_confusion.png:
          cache: false
      - reports/metrics/svm_holdout_calibration.png:
          cache: false
      - reports/metrics/mlp_holdout_calibration.png:
          cache: false
      - reports/metrics/hgb_holdout_calibration.png:
          cache: false
      - reports/metrics/hgb_ref_holdout_calibration.png:
          cache: false
    # Every file the stage writes is declared: an undeclared one goes stale when DVC restores
    # the stage from its run-cache (evaluation.md once showed the previous experiment's figures).
    outs:
      - reports/metrics/evaluation.md:
          cache: false
      - reports/metrics/svm_campaign_configs.csv:
          cache: false
      - reports/metrics/mlp_campaign_configs.csv:
          cache: false
      - reports/metrics/hgb_campaign_configs.csv:
          cache: false
      - reports/metrics/hgb_ref_campaign_configs.csv:
          cache: false

# Files inside a stage's output directory are declared here (DVC refuses overlapping outs).
metrics:
  - reports/sensitivity/metrics.json
plots:
  - reports/sensitivity/box_sim_start.png
  - reports/sensitivity/box_sim_stop.png
  - reports/sensitivity/sim_vs_campaign.png
