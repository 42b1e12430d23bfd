"""Classifiers, evaluation, MLflow logging and registry for fault localisation.

Modules (import what you need; this package imports nothing heavy on its own):

- ``features``     feature columns, ranking-based selection, training-table validation
- ``select``       ``RankedFeatureSelector`` (sensitivity ranking, F-test fallback)
- ``svm``          ``make_svm`` pipeline, grouped ``search``/``make_cv``
- ``mlp``          ``TorchMLPClassifier`` (PyTorch, sklearn API) and ``make_mlp``
- ``corner_state`` second head: Δk per corner and softer/healthy/stiffer
- ``baselines``    majority class and the static-deflection (TSMM) rule
- ``evaluate``     metrics dict, rank of the true class, confusion/calibration PNGs
- ``train``        ``from_config`` (Hydra ``model`` node) and ``fit_model``
- ``persist``      save/load fitted estimators (joblib, atomic)
- ``pyfunc``       MLflow pyfunc wrapper (``LocatorModel``)
- ``tracking``     MLflow runs, params, metrics, figures, data hash, model registry
"""
