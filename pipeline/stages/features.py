"""``screenwatch features`` / DVC stage ``features``: one feature table per source.

- ``data/features/sim.parquet``: the simulated runs (features were computed in the
  simulate pass with this same recipe), labels and nuisances, plus ``input.*`` columns.
- ``data/features/campaign.parquet``: every ingested campaign measurement.
- ``data/features/dictionary.csv``: name, unit, description of every column.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path

import numpy as np
import pandas as pd

from pipeline.config import to_dict
from pipeline.features.config import FeatureConfig
from pipeline.features.dictionary import data_dictionary
from pipeline.features.extract import extract_table, write_feature_table
from pipeline.features.shares import add_shares, share_dictionary
from pipeline.io.atomic import atomic_path
from pipeline.io.ingest import INDEX_FILE
from pipeline.io.measurement import read_measurement
from pipeline.learn.features import nan_share
from pipeline.learn.inputs import add_inputs
from pipeline.names import ISOLATOR_KINDS
from pipeline.paths import resolve
from pipeline.presets import load_presets

log = logging.getLogger(__name__)


def sim_table(sim_dir: Path) -> pd.DataFrame:
    """Simulated runs with their features, ``dk`` of the sweep and ``input.*`` columns."""
    t = pd.read_parquet(sim_dir / "features.parquet")
    dks = t[[f"dk_{c}" for c in ("F1R", "F1L", "F2R", "F2L")]].to_numpy()
    # The swept stiffness change of a sensitivity run (the signed largest change).
    t["dk"] = dks[np.arange(len(t)), np.abs(dks).argmax(axis=1)]
    kinds = {p: n["isolator"].get("kind") for p, n in load_presets(sorted(t["preset"].unique())).items()}
    t["isolator_kind"] = t["preset"].map(kinds)
    t["test_id"] = t["run_id"]
    return add_inputs(add_shares(t), "iso_temp_c", "motor_temp_c", "isolator_kind", "weight_setting")


def _kind_of(meta_isolators) -> str | None:
    """The isolator type a measurement's ``isolators`` metadata names; ``None`` (the model's
    ``input.type_*`` NaN) when it names none."""
    if isinstance(meta_isolators, dict):
        kinds = {str(v.get("kind") if isinstance(v, dict) else v).lower() for v in meta_isolators.values()}
        for k in ISOLATOR_KINDS:
            if any(k in x for x in kinds):
                return k
    return None


def campaign_table(meas_dir: Path, fcfg: FeatureConfig) -> pd.DataFrame:
    """Features of every ingested measurement listed in ``index.parquet``."""
    index_path = meas_dir / INDEX_FILE
    if not index_path.exists():
        raise FileNotFoundError(f"{index_path}: no ingested measurements (run `screenwatch ingest` first)")
    index = pd.read_parquet(index_path)
    ms, ids, extra = [], [], []
    for _, row in index.iterrows():
        m = read_measurement(meas_dir / row["file"])
        ms.append(m)
        ids.append(Path(row["file"]).stem)
        st = m.meta.get("static_compression_m") or {}
        extra.append({"file": row["file"], "iso_temp": m.meta.get("temperatures"),
                      "motor_temp": m.meta.get("motor_temperatures"),
                      "weight_setting": m.meta.get("weight_setting"),
                      "isolator_kind": _kind_of(m.meta.get("isolators")),
                      **{f"static_compression_{c}": st.get(c, np.nan) for c in ("F1R", "F1L", "F2R", "F2L")}})
    t = extract_table(ms, fcfg, ids=ids)
    t = pd.concat([t.reset_index(drop=True), pd.DataFrame(extra)], axis=1)
    t = t.loc[:, ~t.columns.duplicated()]
    t = add_inputs(add_shares(t), "iso_temp", "motor_temp", "isolator_kind", "weight_setting")
    return t.drop(columns=["iso_temp", "motor_temp"])


def _jsonable_cols(t: pd.DataFrame) -> pd.DataFrame:
    """Parquet needs one type per column; nested metadata goes in as JSON text."""
    for c in t.columns:
        if t[c].dtype == object and t[c].map(lambda v: isinstance(v, (dict, list))).any():
            t[c] = t[c].map(lambda v: json.dumps(v) if isinstance(v, (dict, list)) else v)
    return t


def mostly_nan_rows(table: pd.DataFrame, features, share: float = 0.5) -> int:
    """How many rows have more than ``share`` of the named feature columns NaN
    (:func:`~pipeline.learn.features.nan_share`, over those columns only)."""
    return int((nan_share(table, features) > share).sum())


def run(cfg) -> dict:
    c = to_dict(cfg)
    fcfg = FeatureConfig.from_dict(c["features"])
    out = resolve(c["paths"]["features"])
    out.mkdir(parents=True, exist_ok=True)
    summary = {}
    sim = sim_table(resolve(c["paths"]["sim"]))
    write_feature_table(_jsonable_cols(sim), out / "sim.parquet", fcfg)
    summary["sim_rows"] = len(sim)
    meas_dir = resolve(c["paths"]["measurements"])
    if (meas_dir / INDEX_FILE).exists():
        camp = campaign_table(meas_dir, fcfg)
        write_feature_table(_jsonable_cols(camp), out / "campaign.parquet", fcfg)
        summary["campaign_rows"] = len(camp)
    dictionary = pd.concat([data_dictionary(fcfg), share_dictionary(fcfg.peaks.n_peaks)], ignore_index=True)
    if "campaign_rows" in summary:
        summary["campaign_rows_mostly_nan"] = mostly_nan_rows(camp, dictionary["name"])
    with atomic_path(out / "dictionary.csv") as tmp:
        dictionary.to_csv(tmp, index=False)
    print(f"features: {summary}; wrote {out}")
    return summary
