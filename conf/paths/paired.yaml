# `paths=paired`: the paths of the default, with the feature tables read from the paired ones
# (each test's commissioning reference beside it as ref.<feature>): train@hgb_ref trains on these.
defaults:
  - default
  - _self_
features: ${.paired}
