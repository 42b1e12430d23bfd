"""Save and load fitted estimators (``models/`` files), atomically."""

from __future__ import annotations

import os
from pathlib import Path

import joblib

from pipeline.io.atomic import atomic_path


def save_estimator(estimator, path: str | os.PathLike) -> Path:
    """Pickle a fitted estimator to ``path`` with joblib, atomically.

    Parameters
    ----------
    estimator : object
        A fitted scikit-learn compatible estimator (the torch MLP stores its weights as
        NumPy arrays, so it pickles without device state).
    path : path-like
        Target file, e.g. ``models/svm.joblib``; parent folders are created.

    Returns
    -------
    pathlib.Path
    """
    with atomic_path(path) as tmp:
        joblib.dump(estimator, tmp)
    return Path(path)


def load_estimator(path: str | os.PathLike):
    """Load an estimator written by :func:`save_estimator`.

    Raises
    ------
    FileNotFoundError
        Naming the path when it does not exist.
    """
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"no saved model at {p}")
    return joblib.load(p)
