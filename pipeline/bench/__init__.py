"""Benchmarks (not tests): ``python -m pipeline.bench {simulate,sweep,features}``.

Each prints its figures, measured in one run, and writes them to ``reports/bench/<name>.json``.
"""
