"""Toy data for the learn tests: 6 Gaussian blobs in 20-D, NaNs sprinkled."""

from __future__ import annotations

import numpy as np
import pandas as pd

from pipeline.names import CORNERS, DK_COLUMNS, FAULT_CLASSES

N_FEATURES = 20


def make_toy(n_per_group: int = 3, n_groups: int = 80, std: float = 2.0, nan_rate: float = 0.05,
             seed: int = 0, shuffle_labels: bool = False) -> pd.DataFrame:
    """A feature table: each group (scenario) is one class; features are blobs."""
    rng = np.random.default_rng(seed)
    centres = rng.normal(0.0, 3.0, size=(len(FAULT_CLASSES), N_FEATURES))
    group = np.repeat(np.arange(n_groups), n_per_group)
    cls = np.repeat(np.arange(n_groups) % len(FAULT_CLASSES), n_per_group)
    X = centres[cls] + rng.normal(0.0, std, size=(len(cls), N_FEATURES))
    X[rng.random(X.shape) < nan_rate] = np.nan
    names = [f"steady.sig{i:02d}.feat" for i in range(N_FEATURES)]
    df = pd.DataFrame(X, columns=names)
    labels = np.asarray(FAULT_CLASSES, dtype=object)[cls]
    if shuffle_labels:
        labels = rng.permutation(labels)
    df["fault_corner"] = labels
    df["group"] = group
    dk = np.zeros((len(df), 4))
    for j, c in enumerate(CORNERS):
        dk[labels == c, j] = -0.2
    dk[labels == "all", :] = -0.2
    for j, col in enumerate(DK_COLUMNS):
        df[col] = dk[:, j]
    return df


def split(df: pd.DataFrame, test_share: float = 0.3, seed: int = 1):
    """Hold out whole groups."""
    rng = np.random.default_rng(seed)
    groups = df["group"].unique()
    test = set(rng.choice(groups, size=int(len(groups) * test_share), replace=False))
    m = df["group"].isin(test).to_numpy()
    return df[~m], df[m]

