"""Scores of a fault locator: accuracy, macro-F1, per-corner precision/recall, plots."""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from sklearn.metrics import accuracy_score, confusion_matrix, f1_score, precision_recall_fscore_support

from pipeline.io.atomic import atomic_path
from pipeline.names import FAULT_CLASSES
from pipeline.plotting import pyplot

PRED_COLUMN = "fault_corner"
PROBA_PREFIX = "p_"


def align_proba(proba, proba_classes: Sequence, classes: Sequence) -> np.ndarray:
    """Re-order/extend probability columns from ``proba_classes`` to ``classes``.

    Classes the model never saw get probability 0.

    Parameters
    ----------
    proba : array-like of shape (n, len(proba_classes))
    proba_classes : sequence
        The model's ``classes_``.
    classes : sequence
        Wanted column order (e.g. ``FAULT_CLASSES``).

    Returns
    -------
    ndarray of shape (n, len(classes))
    """
    proba = np.asarray(proba, dtype=float)
    pc = [str(c) for c in proba_classes]
    if proba.ndim != 2 or proba.shape[1] != len(pc):
        raise ValueError(f"proba shape {proba.shape} does not match {len(pc)} classes")
    unknown = set(pc) - {str(c) for c in classes}
    if unknown:
        raise ValueError(f"model classes {sorted(unknown)} are not among {list(classes)}")
    out = np.zeros((len(proba), len(classes)))
    for j, c in enumerate(classes):
        if str(c) in pc:
            out[:, j] = proba[:, pc.index(str(c))]
    return out


def rank_of_true_class(y_true, proba, classes: Sequence = FAULT_CLASSES) -> np.ndarray:
    """Rank of the true class among the predicted probabilities (1 = ranked first).

    Ties are broken pessimistically (a tie with the true class counts against it).

    Parameters
    ----------
    y_true : array-like of shape (n,)
    proba : array-like of shape (n, len(classes))
    classes : sequence
        Column labels of ``proba``.

    Returns
    -------
    ndarray of int, shape (n,)
    """
    proba = np.asarray(proba, dtype=float)
    idx = {str(c): i for i, c in enumerate(classes)}
    y = [str(v) for v in np.asarray(y_true)]
    missing = sorted(set(y) - set(idx))
    if missing:
        raise ValueError(f"true labels {missing} have no probability column")
    p_true = proba[np.arange(len(y)), [idx[v] for v in y]]
    return (proba >= p_true[:, None]).sum(axis=1).astype(int)


def _finite(v):
    v = float(v)
    return v if math.isfinite(v) else None


def metrics(
    y_true,
    y_pred,
    proba=None,
    classes: Sequence = FAULT_CLASSES,
    proba_classes: Sequence | None = None,
) -> dict:
    """Classification scores as a JSON-ready dict.

    Parameters
    ----------
    y_true, y_pred : array-like of str, shape (n,)
    proba : array-like of shape (n, k), optional
        Class probabilities (columns ``proba_classes``, default ``classes``).
    classes : sequence, default FAULT_CLASSES
        Label order of the confusion matrix and per-class scores.
    proba_classes : sequence, optional
        Columns of ``proba`` when they differ from ``classes`` (the model's ``classes_``).

    Returns
    -------
    dict
        ``n``, ``accuracy``, ``macro_f1`` (over the classes present in ``y_true`` or
        ``y_pred``), ``balanced_accuracy``, ``per_class`` {class: {precision, recall,
        f1, support}} (``None`` where undefined), ``confusion_matrix`` {labels, matrix}
        (rows true, columns predicted); with ``proba`` also ``log_loss``, ``brier``,
        ``top2_accuracy``, ``mean_rank_true``, ``ece`` (top-label calibration error).
    """
    y_true = np.asarray([str(v) for v in np.asarray(y_true)], dtype=object)
    y_pred = np.asarray([str(v) for v in np.asarray(y_pred)], dtype=object)
    classes = [str(c) for c in classes]
    if len(y_true) != len(y_pred):
        raise ValueError(f"y_true has {len(y_true)} rows, y_pred {len(y_pred)}")
    if len(y_true) == 0:
        raise ValueError("no rows to score")
    extra = sorted((set(y_true) | set(y_pred)) - set(classes))
    if extra:
        raise ValueError(f"labels {extra} are not among classes {classes}")
    present = [c for c in classes if c in set(y_true) | set(y_pred)]
    out: dict = {
        "n": int(len(y_true)),
        "accuracy": float(accuracy_score(y_true, y_pred)),
        "macro_f1": float(f1_score(y_true, y_pred, labels=present, average="macro", zero_division=0)),
    }
    true_present = [c for c in classes if c in set(y_true)]
    prec, rec, f1, sup = precision_recall_fscore_support(
        y_true, y_pred, labels=classes, zero_division=np.nan
    )
    out["balanced_accuracy"] = float(np.mean([rec[classes.index(c)] for c in true_present]))
    out["per_class"] = {
        c: {
            "precision": _finite(prec[i]),
            "recall": _finite(rec[i]) if sup[i] > 0 else None,
            "f1": _finite(f1[i]),
            "support": int(sup[i]),
        }
        for i, c in enumerate(classes)
    }
    cm = confusion_matrix(y_true, y_pred, labels=classes)
    out["confusion_matrix"] = {"labels": classes, "matrix": cm.astype(int).tolist()}
    if proba is not None:
        P = align_proba(proba, proba_classes if proba_classes is not None else classes, classes)
        if len(P) != len(y_true):
            raise ValueError(f"proba has {len(P)} rows, y_true {len(y_true)}")
        idx = np.asarray([classes.index(v) for v in y_true])
        p_true = P[np.arange(len(P)), idx]
        onehot = np.zeros_like(P)
        onehot[np.arange(len(P)), idx] = 1.0
        ranks = rank_of_true_class(y_true, P, classes)
        out["log_loss"] = float(-np.mean(np.log(np.clip(p_true, 1e-15, 1.0))))
        out["brier"] = float(np.mean(np.sum((P - onehot) ** 2, axis=1)))
        out["top2_accuracy"] = float(np.mean(ranks <= 2))
        out["mean_rank_true"] = float(np.mean(ranks))
        out["ece"] = float(_ece(y_true, P, classes))
    return out


def _reliability(y_true, P, classes, n_bins: int = 10):
    conf = P.max(axis=1)
    pred = np.asarray(classes, dtype=object)[P.argmax(axis=1)]
    correct = (pred == np.asarray(y_true, dtype=object)).astype(float)
    edges = np.linspace(0.0, 1.0, n_bins + 1)
    which = np.clip(np.digitize(conf, edges[1:-1], right=True), 0, n_bins - 1)
    rows = []
    for b in range(n_bins):
        m = which == b
        if m.any():
            rows.append((edges[b], edges[b + 1], conf[m].mean(), correct[m].mean(), int(m.sum())))
    return rows, conf, correct


def _ece(y_true, P, classes, n_bins: int = 10) -> float:
    rows, conf, _ = _reliability(y_true, P, classes, n_bins)
    n = len(conf)
    return sum(cnt / n * abs(acc - c) for _, _, c, acc, cnt in rows)


def accuracy_by_bins(y_true, y_pred, values, edges: Sequence[float]) -> list[dict]:
    """Accuracy of the rows whose ``values`` fall in each bin ``[edges[i], edges[i + 1])``.

    The last bin is closed, so a value equal to ``edges[-1]`` counts; values outside the
    edges or NaN are left out.  Where the errors lie along one nuisance or the fault size.

    Parameters
    ----------
    y_true, y_pred : array-like of str, shape (n,)
    values : array-like of float, shape (n,)
        E.g. the fault size ``max |dk|`` (fraction) or the mass change of each row.
    edges : sequence of float, increasing, at least two

    Returns
    -------
    list of dict
        One per bin: ``lo``, ``hi``, ``n`` and ``accuracy`` (None for an empty bin).
    """
    edges = np.asarray(edges, dtype=float)
    if edges.ndim != 1 or len(edges) < 2 or np.any(np.diff(edges) <= 0):
        raise ValueError(f"edges must be at least two increasing values, got {edges.tolist()}")
    v = np.asarray(values, dtype=float)
    truth = [str(t) for t in np.asarray(y_true)]             # as metrics() compares them
    pred = [str(p) for p in np.asarray(y_pred)]
    if not len(v) == len(truth) == len(pred):
        raise ValueError(f"values has {len(v)} rows, y_true {len(truth)} and y_pred {len(pred)}")
    ok = np.asarray(truth, dtype=object) == np.asarray(pred, dtype=object)
    which = np.digitize(v, edges[1:-1], right=False)
    inside = np.isfinite(v) & (v >= edges[0]) & (v <= edges[-1])
    rows = []
    for b in range(len(edges) - 1):
        m = inside & (which == b)
        n = int(m.sum())
        rows.append({"lo": float(edges[b]), "hi": float(edges[b + 1]), "n": n,
                     "accuracy": float(ok[m].mean()) if n else None})
    return rows


def _is_bins(v) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(b, dict) and {"lo", "hi", "accuracy"} <= b.keys()
                                                   for b in v)


def flat_metrics(m: dict, prefix: str = "") -> dict[str, float]:
    """Scalar entries of :func:`metrics` flattened for MLflow / DVC (``recall.F2R`` ...).

    A list of :func:`accuracy_by_bins` rows becomes one accuracy per bin, named by its
    edges (``by_fault_size.0.08-0.1``); an empty bin is left out.
    """
    out: dict[str, float] = {}
    for k, v in m.items():
        if k == "confusion_matrix":
            continue
        if _is_bins(v):
            for b in v:
                if b["accuracy"] is not None:
                    out[f"{prefix}{k}.{b['lo']:g}-{b['hi']:g}"] = float(b["accuracy"])
            continue
        if k == "per_class":
            for c, d in v.items():
                for kk, vv in d.items():
                    if vv is not None and kk != "support":
                        out[f"{prefix}{kk}.{c}"] = float(vv)
            continue
        if isinstance(v, dict):
            out.update(flat_metrics(v, prefix=f"{prefix}{k}."))
        elif isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool):
            if math.isfinite(float(v)):
                out[f"{prefix}{k}"] = float(v)
    return out


def write_metrics_json(m: dict, path: str | os.PathLike) -> Path:
    """Write a metrics dict as JSON atomically (DVC ``metrics:`` file)."""
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(_clean(m), indent=2, sort_keys=False) + "\n")
    return Path(path)


def _clean(v):
    if isinstance(v, dict):
        return {str(k): _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if isinstance(v, np.ndarray):
        return _clean(v.tolist())
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _save(fig, path) -> Path:
    import matplotlib.pyplot as plt

    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=120, bbox_inches="tight")
    plt.close(fig)
    return Path(path)


def plot_confusion_matrix(
    y_true,
    y_pred,
    path: str | os.PathLike,
    classes: Sequence = FAULT_CLASSES,
    normalize: bool = True,
    title: str = "Fault localisation",
) -> Path:
    """Confusion-matrix PNG (:func:`confusion_figure`), written atomically to ``path``."""
    return _save(confusion_figure(y_true, y_pred, classes, normalize=normalize, title=title), path)


def confusion_figure(
    y_true,
    y_pred,
    classes: Sequence = FAULT_CLASSES,
    normalize: bool = True,
    title: str = "Fault localisation",
):
    """Confusion matrix: counts in every cell, colour = row-normalised share.

    Parameters
    ----------
    y_true, y_pred : array-like of str
    classes : sequence, default FAULT_CLASSES
    normalize : bool, default True
        Colour by the share of each true class (recall) rather than raw counts.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
        Rows are the true classes, columns the predicted ones, in ``classes`` order.
    """
    plt = pyplot()

    classes = [str(c) for c in classes]
    cm = confusion_matrix([str(v) for v in y_true], [str(v) for v in y_pred], labels=classes)
    rows = cm.sum(axis=1, keepdims=True)
    share = np.divide(cm, rows, out=np.zeros(cm.shape, dtype=float), where=rows > 0)
    colour = share if normalize else cm
    fig, ax = plt.subplots(figsize=(1.1 * len(classes) + 2.0, 1.0 * len(classes) + 1.5))
    im = ax.imshow(colour, cmap="Blues", vmin=0, vmax=1 if normalize else max(cm.max(), 1))
    for i in range(len(classes)):
        for j in range(len(classes)):
            if cm[i, j] == 0 and rows[i, 0] == 0:
                continue
            txt = f"{cm[i, j]}" + (f"\n{share[i, j]:.0%}" if normalize and rows[i, 0] else "")
            ax.text(j, i, txt, ha="center", va="center", fontsize=9,
                    color="white" if colour[i, j] > (0.6 if normalize else 0.6 * cm.max()) else "black")
    ax.set_xticks(range(len(classes)), classes)
    ax.set_yticks(range(len(classes)), classes)
    ax.set_xlabel("predicted corner")
    ax.set_ylabel("true corner")
    acc = float(np.trace(cm)) / max(int(cm.sum()), 1)
    ax.set_title(f"{title}\naccuracy {acc:.1%}, n = {int(cm.sum())}")
    fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04,
                 label="share of true class" if normalize else "count")
    return fig


def plot_calibration(
    y_true,
    proba,
    path: str | os.PathLike,
    classes: Sequence = FAULT_CLASSES,
    proba_classes: Sequence | None = None,
    n_bins: int = 10,
    title: str = "Calibration (top-label)",
) -> Path:
    """Reliability-diagram PNG (:func:`calibration_figure`), written atomically to ``path``."""
    return _save(calibration_figure(y_true, proba, classes, proba_classes, n_bins=n_bins, title=title), path)


def calibration_figure(
    y_true,
    proba,
    classes: Sequence = FAULT_CLASSES,
    proba_classes: Sequence | None = None,
    n_bins: int = 10,
    title: str = "Calibration (top-label)",
):
    """Reliability diagram of the top-label confidence, with a confidence histogram.

    Parameters
    ----------
    y_true : array-like of str
    proba : array-like of shape (n, k)
    classes : sequence, default FAULT_CLASSES
    proba_classes : sequence, optional
        Columns of ``proba`` (the model's ``classes_``) when not ``classes``.
    n_bins : int, default 10
    title : str

    Returns
    -------
    matplotlib.figure.Figure
        Top axes: per non-empty bin, mean confidence (x) against accuracy (y); bottom: the
        histogram of the confidences.
    """
    plt = pyplot()

    classes = [str(c) for c in classes]
    P = align_proba(proba, proba_classes if proba_classes is not None else classes, classes)
    y = np.asarray([str(v) for v in np.asarray(y_true)], dtype=object)
    rows, conf, _ = _reliability(y, P, classes, n_bins)
    ece = _ece(y, P, classes, n_bins)
    fig, (ax, axh) = plt.subplots(2, 1, figsize=(5.0, 6.0), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1]})
    ax.plot([0, 1], [0, 1], ls="--", color="grey", lw=1, label="perfectly calibrated")
    if rows:
        lo, hi, c, acc, cnt = map(np.asarray, zip(*rows))
        ax.bar((lo + hi) / 2, acc, width=(hi - lo) * 0.9, color="tab:blue", alpha=0.35,
               edgecolor="tab:blue", label="accuracy per bin")
        ax.plot(c, acc, "o-", color="tab:blue", label="mean confidence vs accuracy")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1.02)
    ax.set_ylabel("accuracy")
    ax.set_title(f"{title}\nECE {ece:.3f}, n = {len(y)}")
    ax.legend(loc="lower right", fontsize=8, framealpha=0.9)
    axh.hist(conf, bins=np.linspace(0, 1, n_bins + 1), color="tab:grey")
    axh.set_xlabel("top-label confidence")
    axh.set_ylabel("count")
    return fig


def model_features(estimator) -> list[str] | None:
    """Feature columns a fitted estimator was trained on (``feature_names_in_``), if known."""
    names = getattr(estimator, "feature_names_in_", None)
    return None if names is None else [str(n) for n in names]


def output_classes(estimator) -> list[str]:
    """Probability columns of :func:`predict_frame`: ``FAULT_CLASSES`` when the model's
    classes are among them, else the model's own classes."""
    cls = [str(c) for c in estimator.classes_]
    return list(FAULT_CLASSES) if set(cls) <= set(FAULT_CLASSES) else cls


def predict_frame(estimator, X: pd.DataFrame) -> pd.DataFrame:
    """Predicted corner and per-class probabilities for each row of a feature table.

    Parameters
    ----------
    estimator : fitted classifier with ``predict_proba`` and ``classes_``
    X : pandas.DataFrame
        Feature table (extra columns ignored; the trained feature columns must exist).

    Returns
    -------
    pandas.DataFrame
        ``fault_corner`` plus ``p_<class>`` columns, same index as ``X``.
    """
    if not isinstance(X, pd.DataFrame):
        X = pd.DataFrame(X)
    names = model_features(estimator)
    if names is not None:
        absent = [c for c in names if c not in X.columns]
        if absent:
            raise ValueError(
                f"input lacks {len(absent)} feature columns the model needs: {absent[:10]}"
            )
        X = X.loc[:, names].astype(float)
    classes = output_classes(estimator)
    P = align_proba(estimator.predict_proba(X), estimator.classes_, classes)
    out = pd.DataFrame(P, columns=[f"{PROBA_PREFIX}{c}" for c in classes], index=X.index)
    out.insert(0, PRED_COLUMN, np.asarray(classes, dtype=object)[P.argmax(axis=1)])
    return out


def score_table(
    estimator,
    table: pd.DataFrame,
    label: str = "fault_corner",
    classes: Sequence = FAULT_CLASSES,
) -> tuple[dict, pd.DataFrame]:
    """Predict a labelled feature table (hold-out or campaign configs) and score it.

    Parameters
    ----------
    estimator : fitted classifier
    table : pandas.DataFrame
        Feature columns plus ``label``; rows with no label are predicted but not scored.
    label : str, default "fault_corner"
    classes : sequence, default FAULT_CLASSES

    Returns
    -------
    metrics : dict
        :func:`metrics` over the labelled rows (``{}`` when none is labelled).
    predictions : pandas.DataFrame
        :func:`predict_frame` output plus ``true_<label>`` and ``rank_true``.
    """
    pred = predict_frame(estimator, table)
    if label not in table.columns:
        return {}, pred
    y = table[label]
    known = y.notna().to_numpy()
    pred.insert(0, f"true_{label}", y.to_numpy())
    if not known.any():
        return {}, pred
    P = pred.loc[known, [f"{PROBA_PREFIX}{c}" for c in output_classes(estimator)]].to_numpy()
    out_classes = output_classes(estimator)
    yk = y[known].astype(str).to_numpy()
    m = metrics(yk, pred.loc[known, PRED_COLUMN].to_numpy(), P, classes=classes,
                proba_classes=out_classes)
    ranks = np.full(len(pred), np.nan)
    ranks[known] = rank_of_true_class(yk, align_proba(P, out_classes, classes), classes)
    pred["rank_true"] = ranks
    return m, pred
