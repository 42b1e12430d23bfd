"""Synthetic inputs with known answers for the sensitivity tests."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

DK_SWEEP = np.array([-25, -20, -15, -10, -5, 5, 10, 15, 20, 25]) / 100.0  # fractions, no 0

LIN = "start.F2R_z.psd_rms"    # 10 + 0.2·Δk[%]   → γ = 1, s = 0.2 per % fault
QUAD = "start.F1R_z.psd_rms"    # 4 + 0.01·Δk[%]²  → γ = 0 on the symmetric sweep
NOISE = "start.F1L_z.psd_rms"    # 2 + N(0, 0.01)   → small |γ|


def known_values(dk_frac: np.ndarray, rng: np.random.Generator) -> dict[str, np.ndarray]:
    k = 100.0 * np.asarray(dk_frac, dtype=float)
    return {LIN: 10.0 + 0.2 * k, QUAD: 4.0 + 0.01 * k**2, NOISE: 2.0 + rng.normal(0.0, 0.01, k.shape)}


def sim_table(extra: dict[str, tuple[float, np.ndarray]] | None = None, presets=("resatec_new",),
              sweeps=("all",), seed: int = 0) -> pd.DataFrame:
    """Baseline + sweeps; ``extra`` maps column -> (baseline value, values over DK_SWEEP)."""
    rng = np.random.default_rng(seed)
    rows = []
    for preset in presets:
        base = known_values(np.array([0.0]), np.random.default_rng(seed + 1000))
        base[NOISE] = np.array([2.0])
        b = {c: float(v[0]) for c, v in base.items()}
        for c, (bv, _) in (extra or {}).items():
            b[c] = bv
        rows.append({"preset": preset, "sweep": "baseline", "dk": 0.0, "fault_corner": "none", "seed": 1, **b})
        for sweep in sweeps:
            vals = known_values(DK_SWEEP, rng)
            for c, (_, v) in (extra or {}).items():
                vals[c] = np.asarray(v, dtype=float)
            for i, dk in enumerate(DK_SWEEP):
                rows.append({"preset": preset, "sweep": sweep, "dk": dk, "fault_corner": sweep, "seed": 1,
                             **{c: float(v[i]) for c, v in vals.items()}})
    return pd.DataFrame(rows)


def campaign_table(features: dict[str, dict[int, list[float]]], conditions=("cold",), families=("ICP",)) -> pd.DataFrame:
    """``features[col][config]`` = values over repetitions (NaN = missing repetition)."""
    configs = sorted({c for per in features.values() for c in per})
    rows = []
    for fam in families:
        for cond in conditions:
            for cfg in configs:
                n = max(len(per.get(cfg, [])) for per in features.values())
                for r in range(n):
                    row = {"config": cfg, "condition": cond, "repetition": r + 1, "sensor_family": fam}
                    for col, per in features.items():
                        vals = per.get(cfg, [])
                        row[col] = vals[r] if r < len(vals) else np.nan
                    rows.append(row)
    return pd.DataFrame(rows)


@pytest.fixture
def known_sim() -> pd.DataFrame:
    return sim_table()


def all_feature_columns() -> list[str]:
    """The thesis's 376 features among the columns the features package emits (its naming
    is the one source); the FDD columns lie outside the sensitivity bins."""
    from pipeline.features.dictionary import feature_columns
    from pipeline.sensitivity.bins import feature_columns as binned

    return binned(feature_columns())


def full_tables(seed: int = 0, presets=("resatec_new", "coil_d20"), sweeps=("all", "F2R"),
                families=("ICP", "IFM")):
    """Random but plausible simulation, campaign and training tables over all 376 features."""
    rng = np.random.default_rng(seed)
    cols = all_feature_columns()
    base = rng.uniform(1.0, 10.0, len(cols))
    slope = rng.normal(0.0, 0.8, len(cols))
    rows = []
    for preset in presets:
        rows.append({"preset": preset, "sweep": "baseline", "dk": 0.0, "fault_corner": "none", **dict(zip(cols, base))})
        for sw in sweeps:
            for dk in DK_SWEEP:
                v = base * (1 + slope * dk + 0.3 * dk**2) + rng.normal(0, 0.02, len(cols))
                rows.append({"preset": preset, "sweep": sw, "dk": dk, "fault_corner": sw, **dict(zip(cols, v))})
    sim = pd.DataFrame(rows)
    dk_of = {1: 0.10, 3: 0.10, 4: -0.22, 7: -0.22, 2: 0.0, 5: 0.0}
    rows = []
    for fam in families:
        for cond, warm in (("cold", 1.0), ("hot", 0.97)):
            for cfg, dk in dk_of.items():
                for rep in range(1, 6):
                    v = warm * base * (1 + slope * dk) * (1 + rng.normal(0, 0.01, len(cols)))
                    rows.append({"config": cfg, "condition": cond, "repetition": rep, "sensor_family": fam,
                                 **dict(zip(cols, v))})
    camp = pd.DataFrame(rows)
    rows = []
    for g in range(4):
        for i in range(24):
            y = ("none", "F1R", "F2R", "all")[i % 4]
            v = base * (1 + rng.normal(0, 0.05, len(cols)))
            if y != "none":
                v[: 8] *= 1.3 if y == "all" else 1.15
            rows.append({"fault_corner": y, "group": g, **dict(zip(cols, v))})
    train = pd.DataFrame(rows)
    return sim, camp, train
