"""Corner shares: each corner's part of a feature summed over the four corners.

A softer isolator lets its corner move more in the rigid-body modes, so *where* the
motion goes localises the fault, while material build-up, hot elastomers, speed and
weight setting scale all four corners alike and largely cancel in the share.  The thesis
compared corners by eye; these columns make that comparison a feature.  Named
``share.<phase>.<corner>_<dir>.<feature>`` (dimensionless, 0-1) so they sit outside the
thesis's 23 sensitivity bins.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from pipeline.names import CORNERS

PHASES = ("start", "stop")
PEAK_METRICS = ("mag", "rms")


def share_specs(n_peaks: int = 3) -> list[tuple[str, list[str]]]:
    """``(base name, [the 4 corner columns])`` of every share family."""
    specs = []
    for phase in PHASES:
        for d in ("z", "x"):
            feats = [f"peak{k}.{m}" for k in range(1, n_peaks + 1) for m in PEAK_METRICS] + ["psd_rms"]
            for f in feats:
                specs.append((f"{phase}.{{corner}}_{d}.{f}", [f"{phase}.{c}_{d}.{f}" for c in CORNERS]))
    specs.append(("steady.{corner}.orbit_length", [f"steady.{c}.orbit_length" for c in CORNERS]))
    return specs


def share_columns(n_peaks: int = 3) -> list[str]:
    return [f"share.{base.format(corner=c)}" for base, _ in share_specs(n_peaks) for c in CORNERS]


def add_shares(table: pd.DataFrame, n_peaks: int = 3) -> pd.DataFrame:
    """``table`` with the corner-share columns appended (NaN where any corner is NaN).

    Parameters
    ----------
    table : pandas.DataFrame
        Feature table with ``<phase>.<corner>_<dir>.<feature>`` columns.
    """
    new = {}
    for base, cols in share_specs(n_peaks):
        present = [c for c in cols if c in table]
        vals = (table.reindex(columns=cols).to_numpy(dtype=float) if len(present) == 4
                else np.full((len(table), 4), np.nan))
        total = vals.sum(axis=1, keepdims=True)
        with np.errstate(invalid="ignore", divide="ignore"):
            share = np.where(total > 0, vals / total, np.nan)
        for j, c in enumerate(CORNERS):
            new[f"share.{base.format(corner=c)}"] = share[:, j]
    return pd.concat([table.drop(columns=[k for k in new if k in table]).reset_index(drop=True),
                      pd.DataFrame(new)], axis=1)


def share_dictionary(n_peaks: int = 3) -> pd.DataFrame:
    rows = [{"name": n, "unit": "1", "description": "corner share: this corner's value over the sum of the four "
             f"corners' ({n[len('share.'):]})"} for n in share_columns(n_peaks)]
    return pd.DataFrame(rows)


def share_values(values, n_peaks: int = 3) -> dict[str, float]:
    """The corner shares of one test's feature dict (``{column: value}``)."""
    row = add_shares(pd.DataFrame([dict(values)]), n_peaks)
    return {c: float(row.at[0, c]) for c in share_columns(n_peaks)}
