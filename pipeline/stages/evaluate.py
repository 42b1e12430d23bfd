"""``screenwatch evaluate`` / DVC stage ``evaluate``: both hold-outs, every model, every baseline.

(a) the simulated hold-out, whose nuisances go beyond training; (b) the campaign
configurations 1-9 (sim-to-real).  Beside the models: a majority-class baseline, the
static-deflection rule (TSMM) where static compressions are known, and an SVM on the
sensitivity-ranked features vs one on all features.  Nothing here is tuned on the
campaign: models and thresholds come from the training rows.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Sequence
from pathlib import Path

import mlflow
import numpy as np
import pandas as pd
from sklearn.metrics import accuracy_score, f1_score

from pipeline.config import to_dict
from pipeline.io.atomic import atomic_path, write_text
from pipeline.learn.baselines import StaticDeflectionRule, make_majority
from pipeline.learn.evaluate import (accuracy_by_bins, flat_metrics, metrics, plot_calibration, plot_confusion_matrix, predict_frame,
                                     rank_of_true_class, write_metrics_json)
from pipeline.learn.corner_state import evaluate_corner_state
from pipeline.learn.features import nan_share
from pipeline.learn.persist import load_estimator
from pipeline.learn.svm import make_svm
from pipeline.learn.tracking import BUNDLE_TAG, configure, find_bundle_run
from pipeline.names import CORNERS, DK_COLUMNS, FAULT_CLASSES
from pipeline.paths import resolve
from pipeline.reference.pairing import REF, reads_reference
from pipeline.stages.train import EXPERIMENT as TRAIN_EXPERIMENT
from pipeline.stages.train import load_ranking, training_rows

log = logging.getLogger(__name__)
STATIC = [f"static_compression_{c}" for c in CORNERS]


def _proba(frame: pd.DataFrame) -> np.ndarray:
    return frame[[f"p_{c}" for c in FAULT_CLASSES]].to_numpy()


def unscorable(table: pd.DataFrame, features: list[str], max_nan: float) -> pd.Series:
    """Rows with more than ``max_nan`` of the model's vibration features NaN (saturated, masked).

    Only the test's own features count, as ``screenwatch score`` counts them: a reference
    model's ``ref.<feature>`` columns are its record's, not the test's.
    """
    vib = [f for f in features if not f.startswith(("input.", REF))]
    # a column the table lacks counts as NaN, as score_rows reindexes it
    return nan_share(table.reindex(columns=vib), vib) > max_nan


def score_rows(est, table: pd.DataFrame, features: list[str]) -> pd.DataFrame:
    X = table.reindex(columns=features).astype(float)
    return predict_frame(est, X)


def campaign_report(table: pd.DataFrame, pred: pd.DataFrame, ok: pd.Series) -> tuple[pd.DataFrame, dict]:
    """Per configuration: mean probabilities over its scorable tests, the verdict, the rank of the truth."""
    t = pd.concat([table[["config", "condition", "sensor_family", "fault_corner"]].reset_index(drop=True),
                   pred.rename(columns={"fault_corner": "predicted"}).reset_index(drop=True)], axis=1)
    t["scorable"] = ok.to_numpy()
    rows = []
    for cfg_no, g in t.groupby("config"):
        s = g[g["scorable"]]
        truth = str(g["fault_corner"].iloc[0])
        row = {"config": int(cfg_no), "truth": truth, "n_tests": len(g), "n_scorable": len(s)}
        if len(s):
            P = s[[f"p_{c}" for c in FAULT_CLASSES]].mean().to_numpy()
            order = np.argsort(-P)
            row.update({f"p_{c}": float(P[i]) for i, c in enumerate(FAULT_CLASSES)})
            row["predicted"] = FAULT_CLASSES[order[0]]
            row["rank_of_truth"] = int(rank_of_true_class([truth], P[None, :])[0])
            # share of this config's tests whose own verdict is the truth
            row["test_accuracy"] = float((s[[f"p_{c}" for c in FAULT_CLASSES]].to_numpy().argmax(1)
                                          == FAULT_CLASSES.index(truth)).mean())
        else:
            row.update({"predicted": "unscorable", "rank_of_truth": None, "test_accuracy": None})
        rows.append(row)
    per_config = pd.DataFrame(rows)
    scored = per_config[per_config["rank_of_truth"].notna()]
    summary = {"configs_scored": int(len(scored)), "configs_truth_ranked_first": int((scored["rank_of_truth"] == 1).sum()),
               "configs_correct": int((scored["predicted"] == scored["truth"]).sum())}
    keep = ok.to_numpy()
    if keep.any():
        p = pred[keep]
        summary["tests"] = metrics(table["fault_corner"][keep].astype(str), p["fault_corner"], _proba(p))
    return per_config, summary


def per_state(y_true, proba, groups, classes: Sequence = FAULT_CLASSES) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean class probabilities over each screen state's repeat tests, and its verdict.

    A plant tests one state of its screen several times, and the campaign already reads a
    configuration from the mean probabilities of its tests; this is the same reading of a
    simulated scenario's repeats (same faults, build-up and temperatures; new speed, motor
    phases, sensors and noise).

    Parameters
    ----------
    y_true : array-like of str, shape (n,)
        Truth per test; it must be one value within each group.
    proba : array-like of float, shape (n, k)
        Class probabilities per test, columns ``classes``.
    groups : array-like, shape (n,)
        Screen state (scenario) of each test.
    classes : sequence, default FAULT_CLASSES

    Returns
    -------
    truth : ndarray of str, shape (g,)
    predicted : ndarray of str, shape (g,)
        The class of the largest mean probability.
    mean_proba : ndarray of float, shape (g, k)

    Raises
    ------
    ValueError
        On mismatched lengths, or a group whose tests disagree on the truth.
    """
    y_true = np.asarray([str(v) for v in np.asarray(y_true)], dtype=object)
    P = np.asarray(proba, dtype=float)
    groups = np.asarray(groups)
    if not len(y_true) == len(P) == len(groups):
        raise ValueError(f"y_true, proba and groups have {len(y_true)}, {len(P)} and {len(groups)} rows")
    if P.ndim != 2 or P.shape[1] != len(classes):
        raise ValueError(f"proba must have shape (n, {len(classes)}), got {P.shape}")
    frame = pd.DataFrame(P).assign(_truth=y_true, _group=groups)
    mixed = frame.groupby("_group")["_truth"].nunique()
    if (mixed > 1).any():
        raise ValueError(f"groups {list(mixed.index[mixed > 1][:5])} mix truths: a state has one fault")
    by = frame.groupby("_group", sort=True)
    mean = by[list(range(len(classes)))].mean().to_numpy()
    truth = by["_truth"].first().to_numpy(dtype=object)
    return truth, np.asarray(classes, dtype=object)[mean.argmax(axis=1)], mean


def grouped_interval(y_true, y_pred, groups, score: str = "macro_f1", confidence: float = 0.95,
                     n_resamples: int = 2000, seed: int = 0) -> dict:
    """Percentile bootstrap interval of a score, resampling whole groups (scenarios).

    A scenario's repeat tests share its fault and slow nuisances, so they are not
    independent draws: resampling rows would make the interval too narrow.  The groups
    are resampled with replacement (scipy.stats.bootstrap over the group indices) and
    each resample is scored on all the rows of the groups it drew.

    Parameters
    ----------
    y_true, y_pred : array-like of str, shape (n,)
    groups : array-like, shape (n,)
        Scenario of each row.
    score : {"macro_f1", "accuracy"}
        Macro-F1 is taken over the classes present in the whole set, as :func:`metrics`.
    confidence : float
        Two-sided confidence level.
    n_resamples : int
    seed : int

    Returns
    -------
    dict
        ``score``, ``estimate`` (on all rows), ``low``, ``high``, ``confidence``,
        ``n_groups``, ``n_resamples``.
    """
    from scipy.stats import bootstrap

    truth = np.asarray([str(v) for v in np.asarray(y_true)], dtype=object)
    pred = np.asarray([str(v) for v in np.asarray(y_pred)], dtype=object)
    groups = np.asarray(groups)
    if not len(truth) == len(pred) == len(groups):
        raise ValueError(f"y_true, y_pred and groups have {len(truth)}, {len(pred)} and {len(groups)} rows")
    if score not in ("macro_f1", "accuracy"):
        raise ValueError(f"score must be 'macro_f1' or 'accuracy', got {score!r}")
    _, inverse = np.unique(groups, return_inverse=True)
    rows = np.split(np.argsort(inverse, kind="stable"), np.cumsum(np.bincount(inverse))[:-1]) if len(groups) else []
    if len(rows) < 2:
        raise ValueError(f"a grouped interval needs at least two groups, got {len(rows)}")
    labels = sorted(set(truth) | set(pred))

    def stat(idx):
        r = np.concatenate([rows[int(i)] for i in idx])
        if score == "accuracy":
            return float(accuracy_score(truth[r], pred[r]))
        return float(f1_score(truth[r], pred[r], labels=labels, average="macro", zero_division=0))

    res = bootstrap((np.arange(len(rows)),), stat, vectorized=False, n_resamples=n_resamples,
                    confidence_level=confidence, method="percentile", rng=np.random.default_rng(seed))
    return {"score": score, "estimate": stat(np.arange(len(rows))), "low": float(res.confidence_interval.low),
            "high": float(res.confidence_interval.high), "confidence": confidence, "n_groups": len(rows),
            "n_resamples": n_resamples}


def score_holdout(est, table: pd.DataFrame, features: list[str], ev: dict) -> tuple[pd.DataFrame, dict]:
    """A model's predictions on a simulated hold-out and its scores there, as ``evaluate`` reports them.

    Returns
    -------
    pred : pandas.DataFrame
        :func:`score_rows` of ``table``.
    res : dict
        ``holdout`` (:func:`metrics`), ``holdout_interval`` (:func:`grouped_interval`, settings
        ``ev["interval"]``), ``holdout_per_state`` (:func:`per_state`) and ``holdout_breakdown``
        (bins ``ev["breakdown"]``).
    """
    truth = table["fault_corner"].astype(str)
    pred = score_rows(est, table, features)
    return pred, {
        "holdout": metrics(truth, pred["fault_corner"], _proba(pred)),
        # a scenario's repeats are not independent tests: the interval resamples whole scenarios
        "holdout_interval": grouped_interval(truth, pred["fault_corner"], table["group"], **(ev.get("interval") or {})),
        # the campaign's reading of a config, applied to each simulated state's repeat tests
        "holdout_per_state": metrics(*per_state(truth, _proba(pred), table["group"])),
        "holdout_breakdown": holdout_breakdown(table, pred["fault_corner"], ev.get("breakdown")),
    }


def static_rule_campaign(campaign: pd.DataFrame, threshold: float) -> dict | None:
    """TSMM rule per isolator type, referenced to that type's healthy configuration (commissioning)."""
    if not set(STATIC) <= set(campaign) or campaign[STATIC].isna().all().all():
        return None
    rows = campaign.drop_duplicates(["config", "condition"]).dropna(subset=STATIC)
    preds, truth = [], []
    for kind, g in rows.groupby("isolator_kind"):
        ref = g[g["fault_corner"] == "none"]
        if ref.empty:
            continue
        rule = StaticDeflectionRule(threshold=threshold, reference="expected",
                                    expected=dict(zip(CORNERS, ref[STATIC].mean().to_numpy())))
        rule.fit(ref[STATIC], ref["fault_corner"])
        preds += list(rule.predict(g[STATIC]))
        truth += list(g["fault_corner"].astype(str))
    return metrics(truth, preds) if truth else None


def holdout_breakdown(table: pd.DataFrame, y_pred, edges: dict) -> dict:
    """Accuracy per bin of each quantity in ``edges`` (:func:`accuracy_by_bins`).

    ``fault_size`` is ``|dk|``, the largest change over the corners (the features stage's
    ``dk``), and counts the faulty tests only (a healthy test has no size); any other key names
    a column of ``table`` (``mass_change``, ``iso_temp_c``).
    """
    truth = table["fault_corner"].astype(str).to_numpy()
    y_pred = np.asarray(y_pred, dtype=object)
    out = {}
    for key, e in (edges or {}).items():
        if key == "fault_size":
            faulty = truth != "none"
            size = table["dk"].abs().to_numpy(dtype=float)
            out[key] = accuracy_by_bins(truth[faulty], y_pred[faulty], size[faulty], e)
        elif key in table.columns:
            out[key] = accuracy_by_bins(truth, y_pred, table[key].to_numpy(dtype=float), e)
        else:
            raise KeyError(f"evaluate.breakdown.{key}: no such column in the hold-out table")
    return out


def scoring_tables(feature_dir) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """The simulated hold-out rows of ``feature_dir/sim.parquet`` and the labelled operational
    campaign tests of ``feature_dir/campaign.parquet`` (``None`` without that file)."""
    sim = pd.read_parquet(feature_dir / "sim.parquet")
    holdout = sim[(sim["dataset"] == "holdout") & (sim["error"] == "")].reset_index(drop=True)
    camp_path = feature_dir / "campaign.parquet"
    campaign = None
    if camp_path.exists():
        campaign = pd.read_parquet(camp_path)
        if "kind" in campaign:
            campaign = campaign[campaign["kind"] == "operational"]
        campaign = campaign[campaign["fault_corner"].notna()].reset_index(drop=True)
    return holdout, campaign


def load_trained(models_dir, name: str) -> tuple[object, dict]:
    """The fitted locator ``models/<name>/model.joblib`` and the ``meta.json`` the train stage
    wrote beside it (its input columns under ``"features"``).

    Raises
    ------
    FileNotFoundError
        Naming the model folder, when either file is missing.
    ValueError
        Naming ``meta.json``, when it is not JSON or lists no features.
    """
    folder = Path(models_dir) / name
    meta_path = folder / "meta.json"
    est = load_estimator(folder / "model.joblib")
    if not meta_path.is_file():
        raise FileNotFoundError(f"{folder}: model.joblib has no meta.json beside it (the train stage writes both)")
    try:
        meta = json.loads(meta_path.read_text())
    except ValueError as exc:
        raise ValueError(f"{meta_path}: not readable JSON ({exc})") from exc
    if not isinstance(meta, dict) or not meta.get("features"):
        raise ValueError(f"{meta_path}: lists no 'features' (the model's input columns)")
    return est, meta


def paired_tables(paired_dir) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """:func:`scoring_tables` of the paired tables, for a model read against the commissioning reference.

    Raises
    ------
    FileNotFoundError, ValueError
        Naming the stage or setting to fix, when the tables or their hold-out are absent.
    """
    if not (paired_dir / "sim.parquet").exists():
        raise FileNotFoundError(f"{paired_dir / 'sim.parquet'}: no paired tables for a model read against the "
                                "commissioning reference (run the pair_reference stage first)")
    holdout, campaign = scoring_tables(paired_dir)
    if holdout.empty:
        raise ValueError(f"{paired_dir / 'sim.parquet'} has no hold-out tests: reference.datasets must list holdout "
                         "for evaluate to score a model read against the commissioning reference")
    return holdout, campaign


def run(cfg) -> dict:
    c = to_dict(cfg)
    ev = c.get("evaluate") or {}
    max_nan = float(ev.get("max_nan_fraction", 0.5))
    feats = resolve(c["paths"]["features"])
    reports = resolve(c["paths"]["reports"]) / "metrics"
    models_dir = resolve(c["paths"]["models"])
    plain = scoring_tables(feats)
    holdout, campaign = plain
    train = training_rows(feats)
    paired: tuple | None = None
    configure(c["tracking"]["uri"])
    summary: dict = {}
    names = [n for n in ev.get("models", ["svm", "mlp"]) if (models_dir / n / "model.joblib").exists()]
    if not names:
        raise FileNotFoundError(f"no trained model under {models_dir} (run `screenwatch train` first)")
    lines = ["# Evaluation", "", f"Training rows: {len(train)}; simulated hold-out rows: {len(holdout)}; "
             f"campaign tests: {0 if campaign is None else len(campaign)}.", ""]
    for name in names:
        est, meta = load_trained(models_dir, name)
        features = meta["features"]
        holdout, campaign = plain
        referenced = reads_reference(features)
        if referenced:
            # a model read against the commissioning reference scores the paired tables
            paired = paired or paired_tables(resolve(c["paths"]["paired"]))
            holdout, campaign = paired
        pred, scored = score_holdout(est, holdout, features, ev)
        res: dict = {"model": name, **scored}
        if referenced:
            res["reference"] = json.loads((resolve(c["paths"]["paired"]) / "pairing.json").read_text())
        head_path = models_dir / name / "corner_state.joblib"
        if head_path.exists():
            head = load_estimator(head_path)
            dk_pred = head.predict(holdout.reindex(columns=features))
            res["holdout_corner_state"] = evaluate_corner_state(holdout[list(DK_COLUMNS)], dk_pred, band=head.band)
        figs = [plot_confusion_matrix(holdout["fault_corner"].astype(str), pred["fault_corner"],
                                      reports / f"{name}_holdout_confusion.png", title=f"{name}: simulated hold-out"),
                plot_calibration(holdout["fault_corner"].astype(str), _proba(pred), reports / f"{name}_holdout_calibration.png")]
        if campaign is not None and len(campaign):
            ok = ~unscorable(campaign, features, max_nan)
            cpred = score_rows(est, campaign, features)
            per_config, csum = campaign_report(campaign, cpred, ok)
            res["campaign"] = csum
            with atomic_path(reports / f"{name}_campaign_configs.csv") as tmp:
                per_config.to_csv(tmp, index=False)
            res["campaign_configs"] = per_config.replace({np.nan: None}).to_dict(orient="records")
        write_metrics_json(res, reports / f"{name}.json")
        summary[name] = {"holdout_accuracy": res["holdout"]["accuracy"], "holdout_macro_f1": res["holdout"]["macro_f1"],
                         "holdout_macro_f1_low": res["holdout_interval"]["low"],
                         "holdout_macro_f1_high": res["holdout_interval"]["high"],
                         "holdout_state_macro_f1": res["holdout_per_state"]["macro_f1"],
                         **({"campaign_truth_ranked_first": res["campaign"]["configs_truth_ranked_first"],
                             "campaign_configs_scored": res["campaign"]["configs_scored"]} if "campaign" in res else {})}
        run_id = find_bundle_run(models_dir / name / "model.joblib", TRAIN_EXPERIMENT)
        if run_id is None:
            log.warning("%s: no run in MLflow experiment %r trained this model.joblib (its %s tag); the "
                        "hold-out metrics go to reports/metrics only", models_dir / name, TRAIN_EXPERIMENT, BUNDLE_TAG)
        else:
            with mlflow.start_run(run_id=run_id):
                mlflow.log_metrics({k: v for k, v in flat_metrics(res["holdout"], "holdout_").items() if v == v})
                mlflow.log_metrics({"holdout_macro_f1_low": res["holdout_interval"]["low"],
                                    "holdout_macro_f1_high": res["holdout_interval"]["high"]})
                mlflow.log_metrics({k: v for k, v in flat_metrics(res["holdout_per_state"], "holdout_state_").items()
                                    if v == v})
                # accuracy per fault size, build-up and isolator temperature bin (evaluate.breakdown)
                mlflow.log_metrics(flat_metrics(res.get("holdout_breakdown") or {}, "holdout_by_"))
                if "campaign" in res:
                    mlflow.log_metric("campaign_truth_ranked_first", res["campaign"]["configs_truth_ranked_first"])
                for f in figs:
                    mlflow.log_artifact(str(f), "evaluation")
        lines += _model_section(name, res)
    holdout, campaign = plain

    baselines = {}
    maj = make_majority().fit(train[["input.iso_temp_c"]].fillna(0), train["fault_corner"].astype(str).to_numpy())
    mp = maj.predict(holdout[["input.iso_temp_c"]].fillna(0))
    baselines["majority_holdout"] = metrics(holdout["fault_corner"].astype(str), mp)
    ranking = load_ranking(resolve(c["paths"]["reports"]))
    k = int(ev.get("ranked_k", 20))
    # the raw-feature baselines train on the plain table: the first model's features that are not a record's
    fcols = [f for f in load_trained(models_dir, names[0])[1]["features"] if not f.startswith(REF)]
    for label, kwargs in (("svm_ranked_features", {"ranking": ranking, "k_features": k}),
                          ("svm_all_features", {"ranking": None, "k_features": None})):
        if label == "svm_ranked_features" and ranking is None:
            continue
        m = make_svm(**kwargs).fit(train[fcols], train["fault_corner"].astype(str).to_numpy())
        p = predict_frame(m, holdout.reindex(columns=fcols))
        baselines[label] = metrics(holdout["fault_corner"].astype(str), p["fault_corner"], _proba(p))
    if set(STATIC) <= set(holdout):
        rule_scores = []
        for preset, g in holdout.groupby("preset"):
            ref = train[(train["preset"] == preset) & (train["fault_corner"] == "none")]
            rule = StaticDeflectionRule(threshold=float(ev.get("static_threshold", 0.10))).fit(ref[STATIC], ref["fault_corner"])
            rule_scores.append((g["fault_corner"].astype(str).tolist(), list(rule.predict(g[STATIC]))))
        baselines["static_rule_holdout"] = metrics(sum((a for a, _ in rule_scores), []), sum((b for _, b in rule_scores), []))
    if campaign is not None and len(campaign):
        sr = static_rule_campaign(campaign, float(ev.get("static_threshold", 0.10)))
        if sr:
            baselines["static_rule_campaign"] = sr
    write_metrics_json(baselines, reports / "baselines.json")
    summary["baselines"] = {k: {"accuracy": v["accuracy"], "macro_f1": v["macro_f1"]} for k, v in baselines.items()}
    lines += ["## Baselines (simulated hold-out unless named)", "", "| baseline | accuracy | macro-F1 |", "|---|---|---|"]
    lines += [f"| {k} | {v['accuracy']:.3f} | {v['macro_f1']:.3f} |" for k, v in baselines.items()]
    write_metrics_json(summary, reports / "summary.json")
    write_text(reports / "evaluation.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return summary


def _model_section(name: str, res: dict) -> list[str]:
    h = res["holdout"]
    s = res["holdout_per_state"]
    iv = res.get("holdout_interval")
    within = (f"{100 * iv['confidence']:g} % interval {iv['low']:.3f}–{iv['high']:.3f} over its "
              f"{iv['n_groups']} scenarios; ") if iv else ""
    ref = res.get("reference")
    if ref:
        recs = ref.get("campaign", {}).get("records", {})
        rec = ", ".join(f"{k} config {v}" for k, v in recs.items())
        head = [f"Read against the commissioning reference: each simulated test beside its scenario's reference run "
                f"({ref['n_paired']} of {ref['n_tests']} training and hold-out tests paired), each campaign test beside its isolator kind's "
                f"record ({rec}, {ref.get('campaign', {}).get('condition', '')} tests; those configs read their own "
                "record).", ""]
    else:
        head = []
    out = [f"## {name}", "", *head, f"Simulated hold-out: accuracy {h['accuracy']:.3f}, macro-F1 {h['macro_f1']:.3f} "
           f"({within}n = {h['n']} tests); per state, probabilities averaged over its repeat tests: accuracy "
           f"{s['accuracy']:.3f}, macro-F1 {s['macro_f1']:.3f} (n = {s['n']} states).", ""]
    titles = {"fault_size": ("fault size max |Δk|", 100, " %"), "mass_change": ("build-up (mass change)", 100, " %"),
              "iso_temp_c": ("isolator temperature", 1, " °C")}
    for key, bins in res.get("holdout_breakdown", {}).items():
        label, scale, unit = titles.get(key, (key, 1, ""))
        parts = [f"{scale * b['lo']:g}–{scale * b['hi']:g}{unit}: "
                 + ("–" if b["accuracy"] is None else f"{b['accuracy']:.2f}") + f" (n {b['n']})" for b in bins]
        out += [f"Hold-out accuracy by {label}: " + "; ".join(parts) + ".", ""]
    if "holdout_corner_state" in res:
        cs = res["holdout_corner_state"]
        out += [f"Per-corner state: accuracy {cs['state_accuracy']:.3f}, Δk MAE {100 * cs['dk_mae']:.1f} %.", ""]
    if "campaign" in res:
        out += ["Campaign configurations (probabilities averaged over each config's scorable tests):", "",
                "| config | truth | predicted | rank of truth | scorable tests | test accuracy |",
                "|---|---|---|---|---|---|"]
        for r in res["campaign_configs"]:
            acc = "" if r.get("test_accuracy") is None else f"{r['test_accuracy']:.2f}"
            out.append(f"| {r['config']} | {r['truth']} | {r['predicted']} | {r.get('rank_of_truth') or ''} | "
                       f"{r['n_scorable']}/{r['n_tests']} | {acc} |")
        out.append("")
    return out
