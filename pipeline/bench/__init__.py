"""Benchmarks and model studies (not tests): ``python -m pipeline.bench NAME``.

The benchmarks (``simulate``, ``sweep``, ``features``) time the code; the model studies
(``nuisance-split``, ``front-ends``, ``tree-variants``, ``learning-curve``) score design
choices on the nuisance split inside training.  Each prints its figures, measured in one run, and writes them to
``reports/bench/<name>.json``.
"""
