"""What the model studies share: the composed model, its training table, and the splits they score on."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import pandas as pd

from pipeline.learn.shift import training_ranges


@dataclass(frozen=True)
class StudyInputs:
    """One model option's composed config (``cfg``), training ``table``, sensitivity
    ``ranking`` and the training nuisance ``ranges`` (:func:`pipeline.learn.shift.training_ranges`)."""

    cfg: dict
    table: pd.DataFrame
    ranking: pd.DataFrame | None
    ranges: dict


def study_inputs(model: str, *overrides: str) -> StudyInputs:
    """Compose ``model=<model>`` (and ``overrides``, e.g. ``paths=paired``) and read what the
    ``train`` stage would fit it on."""
    from pipeline.config import compose, to_dict
    from pipeline.paths import resolve
    from pipeline.stages.train import load_ranking, training_rows

    cfg = to_dict(compose([f"model={model}", *overrides]))
    return StudyInputs(cfg=cfg, table=training_rows(resolve(cfg["paths"]["features"])),
                       ranking=load_ranking(resolve(cfg["paths"]["reports"])),
                       ranges=training_ranges(cfg["scenarios"]))


def split_limits(cfg: dict, splits: Sequence[tuple[float, float] | None]) -> Iterator[tuple[str, float, float]]:
    """``(key, fit_max, score_min)`` per split; ``None`` is the train stage's (``conf/train``)."""
    configured = cfg["train"]["nuisance_split"]
    for limits in splits:
        fit_max, score_min = limits or (float(configured["fit_max"]), float(configured["score_min"]))
        yield f"fit<={fit_max},score>={score_min}", fit_max, score_min
