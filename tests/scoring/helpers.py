"""Small fitted models in the ``models/<name>/`` bundle layout, and test measurements."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
from sklearn.impute import SimpleImputer
from sklearn.linear_model import LogisticRegression
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler

from pipeline.features.config import FeatureConfig
from pipeline.features.dictionary import feature_columns
from pipeline.features.extract import extract_features
from pipeline.features.synthetic import DEFAULT_MODES, synthetic_test
from pipeline.io.measurement import Measurement, write_measurement
from pipeline.learn.persist import save_estimator
from pipeline.names import CORNERS, FAULT_CLASSES, RPM_CHANNELS, SENSOR_CHANNELS

INPUTS = ["input.iso_temp_c"]
DURATION = 30.0


def shifted_modes(factor: float):
    return tuple((f * factor, z, s) for f, z, s in DEFAULT_MODES)


def measurement(seed: int = 0, factor: float = 1.0, duration: float = DURATION, fs: float = 1200.0, **meta) -> Measurement:
    base = {"temperatures": {c: 12.0 + seed for c in CORNERS}, "isolators": {c: "coil_d20" for c in CORNERS}}
    return synthetic_test(duration, fs, modes=shifted_modes(factor), seed=seed, meta={**base, **meta})


def training_table(n_per_class: int = 4, seed: int = 0) -> pd.DataFrame:
    """Feature rows of synthetic tests whose modes shift with the class (real column names)."""
    rng = np.random.default_rng(seed)
    cols = feature_columns(FeatureConfig())
    rows = []
    for k, cls in enumerate(FAULT_CLASSES):
        for r in range(n_per_class):
            m = measurement(seed=100 + 10 * k + r, factor=0.9 + 0.04 * k)
            v = extract_features(m).values
            row = {c: v[c] for c in cols}
            row["input.iso_temp_c"] = float(rng.uniform(5, 30))
            row["fault_corner"] = cls
            for j, c in enumerate(CORNERS):
                row[f"dk_{c}"] = -0.2 if cls in (c, "all") else 0.0
            rows.append(row)
    return pd.DataFrame(rows)


def fit_locator(table: pd.DataFrame):
    feats = [c for c in table.columns if "." in c]
    X = table[feats]
    est = Pipeline([("impute", SimpleImputer(strategy="median", keep_empty_features=True)),
                    ("scale", StandardScaler()), ("clf", LogisticRegression(max_iter=500, C=0.1))])
    est.fit(X, table["fault_corner"])
    return est, feats


def save_bundle(folder: Path, table: pd.DataFrame, corner_state: bool = True, bands=None) -> Path:
    from pipeline.learn.corner_state import CornerStateModel

    est, feats = fit_locator(table)
    folder.mkdir(parents=True, exist_ok=True)
    save_estimator(est, folder / "model.joblib")
    if corner_state:
        cs = CornerStateModel(k_features=20).fit(table[feats], table[[f"dk_{c}" for c in CORNERS]])
        save_estimator(cs, folder / "corner_state.joblib")
    if bands is not None:
        (folder / "bands").mkdir(exist_ok=True)
        bands.save(folder / "bands" / "coil.json")
    meta = {"features": feats, "feature_config": FeatureConfig().to_dict(), "classes": list(FAULT_CLASSES), "inputs": INPUTS}
    (folder / "meta.json").write_text(json.dumps(meta))
    return folder


def saturated(m: Measurement, channels=SENSOR_CHANNELS[:7]) -> Measurement:
    for ch in channels:
        m.flag("saturated", ch, 0.0, m.duration)
    return m


def no_rpm(m: Measurement) -> Measurement:
    return Measurement(m.data.drop(columns=list(RPM_CHANNELS)), m.fs, dict(m.meta))


def corrupt(path: Path, seed: int = 0) -> Path:
    path.write_bytes(np.random.default_rng(seed).bytes(5000))
    return path


def write_batch(folder: Path) -> dict[str, Path]:
    """Two good tests, a corrupt file, a saturated test, one without rpm, one at 1000 Hz."""
    folder.mkdir(parents=True, exist_ok=True)
    out = {
        "good1": write_measurement(measurement(seed=1, factor=0.9), folder / "good1.parquet"),
        "good2": write_measurement(measurement(seed=2, factor=1.1), folder / "good2.parquet"),
        "corrupt": corrupt(folder / "corrupt.parquet"),
        "saturated": write_measurement(saturated(measurement(seed=3)), folder / "saturated.parquet"),
        "norpm": write_measurement(no_rpm(measurement(seed=4)), folder / "norpm.parquet"),
        "fs1000": write_measurement(measurement(seed=5, fs=1000.0), folder / "fs1000.parquet"),
    }
    return out
