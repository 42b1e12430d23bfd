"""Feature-extraction timing for one 110 s test (the features package measures itself)."""

from pipeline.features.benchmark import run_benchmark


def run() -> dict:
    return run_benchmark()
