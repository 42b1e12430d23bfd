"""Non-vibration inputs a plant knows about each test, as model input columns.

A hot elastomer softens like a uniformly softer isolator set (Table 8), so the isolator
temperature the test card records must reach the model; so must which isolator type is
installed, and the exciter weight setting (the steady orbit scales with it, and the orbit is
what tells a build-up of mass, :mod:`pipeline.learn.physics`).  These columns are named ``input.*`` so that they count as feature columns
(``pipeline.learn.features.feature_columns``) but fall in no sensitivity bin.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np
import pandas as pd

from pipeline.names import ISOLATOR_KINDS

INPUT_COLUMNS = ("input.iso_temp_c", "input.motor_temp_c", "input.weight_setting",
                 *(f"input.type_{k}" for k in ISOLATOR_KINDS))


def _mean(v: Any) -> float:
    if isinstance(v, Mapping):
        vals = [float(x) for x in v.values() if x is not None and np.isfinite(float(x))]
        return float(np.mean(vals)) if vals else np.nan
    try:
        return float(v)
    except (TypeError, ValueError):
        return np.nan


def input_row(iso_temp: Any, motor_temp: Any, kind: str | None, weight_setting: Any = None) -> dict[str, float]:
    """The ``input.*`` values of one test.

    Parameters
    ----------
    iso_temp, motor_temp : float or mapping
        °C; a per-corner / per-motor mapping is averaged.  Unknown -> NaN.
    kind : str or None
        Installed isolator type (``resatec``, ``coil`` or ``rubber``).
    weight_setting : float, optional
        Exciter weight setting, fraction of the full eccentric moment.  Unknown -> NaN.
    """
    row = {"input.iso_temp_c": _mean(iso_temp), "input.motor_temp_c": _mean(motor_temp),
           "input.weight_setting": _mean(weight_setting)}
    for k in ISOLATOR_KINDS:
        row[f"input.type_{k}"] = float(kind == k) if kind else np.nan
    return row


def add_inputs(table: pd.DataFrame, iso_temp: str, motor_temp: str, kind: str,
               weight_setting: str | None = None) -> pd.DataFrame:
    """Append the ``input.*`` columns built from metadata columns of ``table``."""
    weights = table[weight_setting] if weight_setting is not None else [None] * len(table)
    rows = [input_row(a, b, c, w) for a, b, c, w in zip(table[iso_temp], table[motor_temp], table[kind], weights)]
    return pd.concat([table.reset_index(drop=True), pd.DataFrame(rows, columns=list(INPUT_COLUMNS))], axis=1)
