# What the train stage measures beside the grouped CV (issue 8), for every model.
nuisance_split:           # pipeline.learn.shift: a hold-out inside training, beyond its build-up and heat
  enabled: true           # one more fit per model (the locator only, not the state head), with the hyper-
                          # parameters the full fit's search chose: the split scores that configuration
  fit_max: 0.55           # fit on the runs whose nuisance score is at most this ...
  score_min: 0.75         # ... and score the runs at or above this (0 light/cool, 1 heavy/hot end)
# The grouped CV's accuracy per bin of the fault size |dk| (faulty runs only): how small a fault the
# locator finds inside the training ranges, beside the hold-out's figure beyond them (evaluate.breakdown).
fault_size_bins: [0.08, 0.10, 0.15, 0.20, 0.30]   # the drawn range, scenarios.fault.size
