"""Batch scoring of new test measurements with a trained fault locator.

>>> from pipeline.scoring import load_locator, score_paths, write_outputs   # doctest: +SKIP
>>> loc = load_locator("models:/isolator-locator@hgb")
>>> res = score_paths(["data/measurements/c5_cold_operational_r1_ICP.parquet"], loc)
>>> write_outputs(res, "reports/score")
"""

from pipeline.scoring.config import ScoreConfig
from pipeline.scoring.locator import Locator, ModelNotFound, load_locator
from pipeline.scoring.report import write_outputs
from pipeline.scoring.score import ERROR, OK, SKIPPED, UNSCORABLE, ScoreResult, expand_inputs, score_items, score_paths, summary

__all__ = [
    "ERROR", "OK", "SKIPPED", "UNSCORABLE", "Locator", "ModelNotFound", "ScoreConfig", "ScoreResult",
    "expand_inputs", "load_locator", "score_items", "score_paths", "summary", "write_outputs",
]
