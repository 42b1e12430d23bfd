"""Batch scoring: measurement files in, one predictions row per file out.

Each input (a canonical measurement, or a manifest of vendor files that is ingested
first) becomes one or more rows.  Per file: read, check it is scorable (sampling rate,
speed channel, share of model features lost to bad data), extract the features with the
model's recipe, build the model's input row (missing columns NaN, ``input.*`` columns from
the metadata).  The model then predicts all scorable rows at once.

Status per row:

- ``ok``: predicted; ``reason`` empty;
- ``unscorable``: readable, but not fit to score (``reason`` says why);
- ``error``: not readable (``reason`` is the reader's error text, naming the file);
- ``skipped``: a hammer (EMA) record; not a failure.

Nothing is dropped: every input path gives at least one row.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
import warnings
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from pipeline.features.bands import PeakBands
from pipeline.features.config import FeatureConfig
from pipeline.features.dictionary import PSD_SIGNALS
from pipeline.io.errors import InputError
from pipeline.io.ingest import INDEX_FILE
from pipeline.io.measurement import Measurement, read_measurement
from pipeline.io.timestamps import wall_clock
from pipeline.names import CORNERS, FORCE_CHANNEL, RPM_CHANNELS, SENSOR_CHANNELS
from pipeline.reference.pairing import REF, attach, reads_reference, record
from pipeline.scoring.config import ScoreConfig
from pipeline.scoring.locator import Locator, check_input_meta, input_values, select_bands
from pipeline.scoring.plausibility import SteadyCheck, implausible

OK, UNSCORABLE, ERROR, SKIPPED = "ok", "unscorable", "error", "skipped"
FAILED = (UNSCORABLE, ERROR)
MANIFEST_SUFFIXES = (".yaml", ".yml", ".csv")
MEASUREMENT_SUFFIXES = (".parquet", ".pq")


# ----------------------------------------------------------------------------- inputs


@dataclass
class Item:
    """One thing to score: a canonical measurement file, or a failure found before reading."""

    file: str  #: the name the predictions table shows
    path: Path | None = None  #: canonical measurement to read
    error: str | None = None  #: why it failed before reading (status ``error``)
    skip: str | None = None  #: why it is not scored, though nothing is wrong with it (status ``skipped``)
    extra: dict[str, Any] = field(default_factory=dict)


def _resolve(p: str) -> Path:
    from pipeline.paths import resolve

    return resolve(Path(p).expanduser())


def expand_inputs(
    inputs: Sequence[str | os.PathLike],
    work_dir: str | os.PathLike,
    ingest_cfg: Any = None,
) -> tuple[list[Item], list[dict[str, Any]]]:
    """Turn score inputs into :class:`Item` rows; manifests are ingested into ``work_dir``.

    Returns
    -------
    items : list of Item
        In input order; a manifest's measurements first, then its refusals.
    ingests : list of dict
        Per manifest: path, ingest seconds, number of measurements and refusals.
    """
    items: list[Item] = []
    ingests: list[dict[str, Any]] = []
    for k, raw in enumerate(inputs):
        shown = str(raw)
        p = _resolve(shown)
        if p.is_dir():
            # an ingest output folder holds its own index beside the measurements: not one of them
            found = sorted(q for q in p.iterdir() if q.suffix.lower() in MEASUREMENT_SUFFIXES
                           and not q.name.startswith(".") and q.name != INDEX_FILE)
            stale = _not_in_index(p, found)
            found = [q for q in found if q not in stale]
            # a manifest beside them lists vendor files: they are scored too, not left out unsaid
            found += [q for q in (p / "manifest.yaml", p / "manifest.yml", p / "manifest.csv") if q.is_file()][:1]
            if not found and not stale:
                items.append(Item(shown, error=str(InputError(shown, "folder holds no canonical measurements (*.parquet) and no manifest"))))
                continue
            sub, ing = expand_inputs([str(q) for q in found], Path(work_dir) / f"dir{k}", ingest_cfg)
            items += sub + [Item(str(q), skip=f"not in {p / INDEX_FILE}: left by an earlier ingest into this folder, "
                                              "not one of the last ingest's measurements") for q in stale]
            ingests += ing
            continue
        if not p.exists():
            items.append(Item(shown, error=str(InputError(shown, "file does not exist"))))
            continue
        suffix = p.suffix.lower()
        if suffix in MANIFEST_SUFFIXES:
            sub, info = _ingest_manifest(shown, p, Path(work_dir) / f"ingest{k}_{p.stem}", ingest_cfg)
            items += sub
            ingests.append(info)
        elif suffix in MEASUREMENT_SUFFIXES:
            items.append(Item(shown, path=p))
        else:
            items.append(Item(shown, error=str(InputError(
                shown, f"unknown input type {suffix or '(no suffix)'!r}: give a canonical measurement (.parquet) "
                       "or a manifest (.yaml/.csv) that lists vendor files"))))  # fmt: skip
    return items, ingests


def _not_in_index(folder: Path, found: list[Path]) -> list[Path]:
    """The measurements of an ingest output folder that its index does not list (none without one)."""
    index = folder / INDEX_FILE
    if not index.is_file():
        return []
    try:
        listed = set(pd.read_parquet(index, columns=["file"])["file"].astype(str))
    except Exception:  # noqa: BLE001 - an unreadable index decides nothing; every file is scored
        return []
    return [q for q in found if q.name not in listed]


def _ingest_cfg(cfg: Any):
    from pipeline.io.config import IngestConfig

    if isinstance(cfg, IngestConfig):
        return cfg
    if cfg is None:
        return IngestConfig.from_yaml()
    return IngestConfig.from_dict(cfg)


def _ingest_manifest(shown: str, path: Path, out: Path, ingest_cfg: Any) -> tuple[list[Item], dict[str, Any]]:
    from pipeline.io.ingest import ingest

    t0 = time.perf_counter()
    info: dict[str, Any] = {"manifest": shown, "out_dir": str(out)}
    try:
        rep = ingest(path, out, _ingest_cfg(ingest_cfg))
    except InputError as err:
        info.update(seconds=time.perf_counter() - t0, n_measurements=0, n_refused=1)
        return [Item(shown, error=str(err))], info
    items = []
    base = path.parent
    for m in rep.measurements:
        vendor = [str(Path(shown).parent / f) if not Path(f).is_absolute() else f for f in str(m.get("vendor_files", "")).split(";") if f]
        label = ";".join(vendor) or f"{shown}#{m['file']}"
        items.append(Item(label, path=out / m["file"], extra={"manifest": shown, "measurement": Path(m["file"]).stem}))
    for r in rep.refused:
        err = InputError(r["path"], r["problem"], r.get("line"))
        try:
            shown_path = str(Path(shown).parent / Path(r["path"]).relative_to(base))
        except ValueError:
            shown_path = str(r["path"])
        items.append(Item(shown_path, error=str(err), extra={"manifest": shown}))
    info.update(seconds=round(time.perf_counter() - t0, 3), n_measurements=len(rep.measurements), n_refused=len(rep.refused))
    return items, info


# ----------------------------------------------------------------------------- one file


@dataclass(frozen=True)
class Recipe:
    """What a worker needs to assess one file (everything but the estimator)."""

    feature_config: FeatureConfig
    bands: Mapping[str, PeakBands]
    used: tuple[str, ...]
    inputs: tuple[str, ...]
    max_nan_fraction: float = 0.5
    nan_count: str = "quality"
    plot_signal: str = "pitch_R"
    check_units: bool = True

    def bands_for(self, meta) -> PeakBands | None:
        return select_bands(self.bands, meta)


@dataclass
class Assessed:
    """One file after reading and feature extraction (picklable, small)."""

    row: dict[str, Any]
    features: dict[str, float] | None = None  #: model input values; None unless status ok
    plot: dict[str, Any] | None = None  #: light data for the per-file PNG


def _is_natural(reason: str | None) -> bool:
    """A NaN that is the data's answer (the peak is not there), not a data problem."""
    if reason is None:
        return True
    r = reason.strip()
    return (r.startswith("only ") and "peak(s) found" in r) or r.startswith("no peak in this frequency band") \
        or r.startswith("fewer than two radius")


def _quality_summary(m: Measurement) -> dict[str, Any]:
    q = m.quality
    sat = sorted(c for c, s in q["saturated"].items() if s)
    msk = sorted(c for c, s in q["masked"].items() if s)
    parts = []
    if sat:
        parts.append("saturated: " + ",".join(sat))
    if msk:
        n = sum(len(q["masked"][c]) for c in msk)
        parts.append(f"masked: {','.join(msk)} ({n} span{'s' if n != 1 else ''})")
    # NaN or inf samples are no flagged span, but they cost the PSDs of their channel: say so
    bad = {c: int(n) for c in m.data.columns if (n := (~np.isfinite(m.data[c].to_numpy(dtype=float))).sum())}
    if bad:
        parts.append("non-finite samples: " + ", ".join(f"{c} ({n})" for c, n in bad.items()))
    return {"quality_flags": "; ".join(parts), "saturated_channels": ",".join(sat), "masked_channels": ",".join(msk)}


def _meta_row(meta: Mapping[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k in ("test_id", "source", "sensor_family", "config", "condition", "repetition", "id"):
        v = meta.get(k)
        if isinstance(v, (str, int, float)) and not isinstance(v, bool):
            out[k] = v
    if meta.get("fault_corner") is not None:
        out["true_fault_corner"] = str(meta["fault_corner"])
    # ingest keeps each vendor file's start beside meta["files"]; the test began with the first
    rec = meta.get("recorded")
    starts = sorted(w for v in (rec if isinstance(rec, list) else [rec]) if (w := wall_clock(v)) is not None)
    if starts:
        out["recorded"] = starts[0].isoformat(timespec="seconds")
    return out


def _plot_data(m: Measurement, res, signal: str, fmax: float) -> dict[str, Any]:
    d: dict[str, Any] = {"psd": {}, "peaks": {}}
    peaks = res.details.get("peaks", {})
    # The configured signal, else the first one whose PSD was computed (not saturated/missing).
    for cand in (signal, *PSD_SIGNALS):
        if any(k.endswith(f".{cand}") for k in peaks):
            signal = cand
            break
    j = PSD_SIGNALS.index(signal) if signal in PSD_SIGNALS else None
    for phase, spec in res.details.get("psd", {}).items():
        if j is None:
            break
        pk = res.details.get("peaks", {}).get(f"{phase}.{signal}")
        if pk is None:  # missing or bad channel: the PSD column is not meaningful
            d["peaks"][phase] = res.reason(f"{phase}.{signal}.psd_rms") or "n/a"
            continue
        f = spec["f"]
        sel = (f >= 0.5) & (f <= fmax)
        d["psd"][phase] = (np.asarray(f[sel], dtype=np.float32), np.asarray(spec["P"][sel, j], dtype=np.float32))
        d["peaks"][phase] = (np.asarray(pk.freq, dtype=float), np.asarray(pk.mag, dtype=float))
    rpm_cols = [c for c in RPM_CHANNELS if c in m.data]
    if rpm_cols:
        rpm = m.data[rpm_cols].to_numpy(dtype=np.float32).mean(axis=1)
        step = max(1, rpm.size // 600)
        d["rpm"] = (np.arange(0, rpm.size, step, dtype=np.float32) / np.float32(m.fs), rpm[::step].copy())
        spans = res.details.get("spans")
        if spans is not None:
            d["phases"] = {k: (None if v is None else (v[0] / m.fs, v[1] / m.fs)) for k, v in spans.as_dict().items()}
    d["signal"] = signal
    return d


def assess(item: Item, recipe: Recipe, want_plot: bool = True) -> Assessed:
    """Read one file, decide whether it is scorable, and extract the model inputs.

    Never raises for bad input: a problem becomes ``row["status"]`` and ``row["reason"]``.
    """
    from pipeline.features.extract import extract_features

    row: dict[str, Any] = {"file": item.file, "status": OK, "reason": ""}
    row.update({k: v for k, v in item.extra.items() if k in ("manifest", "measurement")})
    if item.error is not None:
        row.update(status=ERROR, reason=item.error)
        return Assessed(row)
    if item.skip is not None:
        row.update(status=SKIPPED, reason=item.skip)
        return Assessed(row)
    try:
        m = read_measurement(item.path)
    except (InputError, ValueError, OSError, KeyError, TypeError) as exc:
        text = str(exc)
        row.update(status=ERROR, reason=text if str(item.path) in text or item.file in text else f"{item.file}: {text}")
        return Assessed(row)
    row.setdefault("measurement", Path(item.path).stem)
    row.update(_meta_row(m.meta))
    row.update(_quality_summary(m))
    if recipe.inputs:
        try:
            check_input_meta(m.meta)
        except ValueError as exc:   # one file's bad metadata must not stop the batch's prediction
            row.update(status=ERROR, reason=f"{item.file}: {exc}")
            return Assessed(row)
    cfg = recipe.feature_config
    channels = set(m.data.columns)
    if m.meta.get("kind") == "hammer" or (FORCE_CHANNEL in channels and not channels & set(RPM_CHANNELS)):
        row.update(status=SKIPPED, reason="hammer (EMA) record; the locator scores operational tests")
        return Assessed(row)
    if abs(m.fs - cfg.fs) > 1e-6 * cfg.fs:
        row.update(status=UNSCORABLE, reason=f"sampled at {m.fs:g} Hz; the model's feature recipe expects {cfg.fs:g} Hz")
        return Assessed(row)
    if not channels & set(RPM_CHANNELS):
        row.update(status=UNSCORABLE, reason=f"no speed channel ({' or '.join(RPM_CHANNELS)}): phases cannot be cut")
        return Assessed(row)
    if not channels & set(SENSOR_CHANNELS):
        row.update(status=UNSCORABLE, reason="none of the sensor channels " + ", ".join(SENSOR_CHANNELS) + " is present")
        return Assessed(row)
    if recipe.check_units:
        why_not = implausible(m, SteadyCheck(min_rpm=cfg.min_rpm, steady_tol=cfg.steady_tol))
        if why_not:
            row.update(status=UNSCORABLE, reason=why_not)
            return Assessed(row)
    try:
        res = extract_features(m, cfg, recipe.bands_for(m.meta), keep_details=want_plot)
    except Exception as exc:  # noqa: BLE001 - the batch goes on; the row says why
        row.update(status=ERROR, reason=f"{item.file}: feature extraction failed ({type(exc).__name__}: {exc})")
        return Assessed(row)
    from pipeline.features.shares import share_values

    values = {**res.values, **share_values(res.values, cfg.peaks.n_peaks)}
    inputs = set(recipe.inputs)
    # Corner shares derive from the other features: their NaNs are already counted there.
    used = [c for c in recipe.used if c not in inputs and not c.startswith("share.")]
    vals = np.array([values.get(c, np.nan) for c in used], dtype=float)
    nan = ~np.isfinite(vals)
    why: Counter = Counter()
    n_quality = 0
    for c, is_nan in zip(used, nan):
        if not is_nan:
            continue
        r = res.reason(c) if c in values else "not produced by the feature recipe"
        if not _is_natural(r):
            n_quality += 1
            why[" ".join(str(r).split())] += 1
    row.update(n_features=len(used), n_nan_features=int(nan.sum()), n_quality_nan=n_quality)
    counted = n_quality if recipe.nan_count == "quality" else int(nan.sum())
    frac = counted / len(used) if used else 0.0
    plot = _plot_data(m, res, recipe.plot_signal, 1.25 * cfg.peaks.search_band[1]) if want_plot else None
    if frac > recipe.max_nan_fraction:
        what = "lost to bad data" if recipe.nan_count == "quality" else "NaN"
        top = "; ".join(f"{r[:140]} ({n})" for r, n in why.most_common(2))
        row.update(status=UNSCORABLE, reason=f"{counted} of {len(used)} model features {what} "
                   f"({100 * frac:.0f} % > {100 * recipe.max_nan_fraction:.0f} %)" + (f": {top}" if top else ""))  # fmt: skip
        return Assessed(row, plot=plot)
    feats = {k: float(v) for k, v in values.items()}
    feats.update(input_values(m.meta, list(recipe.inputs)))
    return Assessed(row, features=feats, plot=plot)


def _assess_many(args: tuple[list[Item], Recipe, list[bool]]) -> list[Assessed]:
    items, recipe, plots = args
    return [assess(i, recipe, p) for i, p in zip(items, plots)]


# ----------------------------------------------------------------------------- batch


@dataclass
class ScoreResult:
    """A scored batch: the predictions table and what the report draws."""

    table: pd.DataFrame
    plots: dict[int, dict[str, Any]]
    locator: Locator
    classes: list[str]
    ingests: list[dict[str, Any]] = field(default_factory=list)
    seconds: dict[str, float] = field(default_factory=dict)
    reference: list[str] = field(default_factory=list)   #: the commissioning files every test was read against

    @property
    def n_failed(self) -> int:
        return int(self.table["status"].isin(FAILED).sum()) if len(self.table) else 0

    def counts(self) -> dict[str, int]:
        c = self.table["status"].value_counts().to_dict() if len(self.table) else {}
        return {s: int(c.get(s, 0)) for s in (OK, UNSCORABLE, ERROR, SKIPPED)}


def recipe_for(locator: Locator, cfg: ScoreConfig, features_cfg: FeatureConfig | Mapping | None = None) -> Recipe:
    """The per-file recipe: the model's feature config, else ``features_cfg``, else defaults."""
    fc = locator.feature_config
    if fc is None:
        fc = features_cfg if isinstance(features_cfg, FeatureConfig) else FeatureConfig.from_dict(features_cfg)
    # a file yields test features; the ref.<feature> columns come from the reference record
    used = tuple(u for u in locator.used if not u.startswith(REF))
    inputs = tuple(u for u in locator.inputs if not u.startswith(REF))
    return Recipe(feature_config=fc, bands=dict(locator.bands), used=used, inputs=inputs,
                  max_nan_fraction=float(cfg.max_nan_fraction), nan_count=cfg.nan_count, plot_signal=cfg.plot_signal,
                  check_units=bool(cfg.check_units))  # fmt: skip


def _run_assess(items: list[Item], recipe: Recipe, plots: list[bool], workers: int) -> list[Assessed]:
    workers = workers or os.cpu_count() or 1
    n_work = sum(i.error is None for i in items)
    if workers <= 1 or n_work < 4:
        return _assess_many((items, recipe, plots))
    from concurrent.futures import ProcessPoolExecutor

    n = min(workers, n_work)
    chunks = [(items[k::n], recipe, plots[k::n]) for k in range(n)]
    out: list[Assessed | None] = [None] * len(items)
    with ProcessPoolExecutor(max_workers=n) as pool:
        for k, res in enumerate(pool.map(_assess_many, chunks)):
            for j, a in enumerate(res):
                out[k + j * n] = a
    return out  # type: ignore[return-value]


def _impossible_dk(d: Mapping[str, Any]) -> str:
    """A flag for an estimated stiffness change at or below -100 %: no mount loses more than all of
    its stiffness, so the test lies outside what the corner-state model learnt."""
    bad = [f"{c} {d[f'dk_est_{c}']:+.0%}" for c in CORNERS if d.get(f"dk_est_{c}", 0.0) <= -1.0]
    return f"impossible dk_est ({', '.join(bad)}): the test is outside what the model learnt" if bad else ""


def _top2(P: np.ndarray, classes: list[str]) -> tuple[list, list, list, list]:
    order = np.argsort(-P, axis=1, kind="stable")
    rows = np.arange(len(P))
    c = np.asarray(classes, dtype=object)
    second = order[:, 1] if P.shape[1] > 1 else order[:, 0]
    return list(c[order[:, 0]]), list(P[rows, order[:, 0]]), list(c[second]), list(P[rows, second])


def _age_flag(test: str | None, window: tuple[str, str] | None, max_days: float) -> tuple[float | None, str]:
    """Days from the commissioning record's latest test to a test, and a flag when the record is
    stale or the test predates the record's first test by more than a day."""
    t = wall_clock(test)
    if t is None or window is None:
        return None, ""
    first, last = (wall_clock(w) for w in window)
    days = (t - last).total_seconds() / 86400.0
    if days > max_days:
        return days, (f"reference record {days:.0f} days older than this test (> score.reference_max_age_days = "
                      f"{max_days:g}): record the screen's commissioning tests again")
    before = (first - t).total_seconds() / 86400.0
    if before > 1.0:
        return days, f"test recorded {before:.0f} days before its reference record: the wrong record?"
    return days, ""


def reference_record(items: list[Item], recipe: Recipe) -> tuple[pd.Series, list[str], set[str], tuple[str, str] | None]:
    """The commissioning record of reference ``items``: the feature-wise median of their operational tests.

    A hammer (EMA) record among them is skipped, as scoring skips one.

    Returns
    -------
    record : pandas.Series
    files : list of str
        The files the record was made of.
    families : set of str
        Their sensor families (``sensor_family`` metadata), where they name one.
    recorded : (str, str) or None
        The earliest and latest start among them (ISO 8601), where their files give one.

    Raises
    ------
    ValueError
        When there is no operational reference test, or one of them cannot be read or
        scored: a record built from part of them would read every test against the wrong screen.
    """
    if not items:
        raise ValueError("this model reads each test against the screen's commissioning record: give its "
                         "commissioning tests with --reference PATH (score.reference=[...])")
    got = [assess(i, recipe, want_plot=False) for i in items]
    bad = [a.row for a in got if a.features is None and a.row["status"] != SKIPPED]
    if bad:
        raise ValueError("commissioning reference not usable: " + "; ".join(
            f"{r['file']}: {r['status']} ({r['reason']})" for r in bad[:5]))
    use = [a for a in got if a.features is not None]
    if not use:
        raise ValueError(f"commissioning reference: none of the {len(items)} file(s) is an operational test "
                         f"({got[0].row['file']}: {got[0].row['reason']})")
    families = {str(a.row["sensor_family"]) for a in use if a.row.get("sensor_family")}
    dates = sorted(a.row["recorded"] for a in use if a.row.get("recorded"))  # _meta_row's: parsed, one format
    return (record(pd.DataFrame([a.features for a in use]), recipe.used), [a.row["file"] for a in use], families,
            (dates[0], dates[-1]) if dates else None)


def score_items(
    items: list[Item],
    locator: Locator,
    cfg: ScoreConfig | None = None,
    features_cfg: FeatureConfig | Mapping | None = None,
    reference: list[Item] | None = None,
) -> ScoreResult:
    """Score prepared items (see :func:`expand_inputs`): assess each, predict the batch at once.

    ``reference`` (items as :func:`expand_inputs` makes them) are the screen's commissioning
    tests, for a locator that reads a reference (:func:`reads_reference`); each input is read
    against their :func:`reference_record`.
    """
    cfg = cfg or ScoreConfig()
    t0 = time.perf_counter()
    recipe = recipe_for(locator, cfg, features_cfg)
    ref = None
    if reads_reference(locator.features):
        ref = reference_record(list(reference or []), recipe)
    elif reference:
        warnings.warn(f"model {locator.source} reads tests alone: score.reference ignored", UserWarning, stacklevel=2)
    n_plots = cfg.n_plots
    want = [n_plots is None or k < n_plots for k in range(len(items))]
    assessed = _run_assess(items, recipe, want, cfg.workers)
    t1 = time.perf_counter()
    rows = [a.row for a in assessed]
    ok_idx = [k for k, a in enumerate(assessed) if a.features is not None]
    classes = list(locator.classes)
    pcols = [f"p_{c}" for c in classes]
    pred_cols: dict[int, dict[str, Any]] = {}
    if ok_idx:
        X = pd.DataFrame([assessed[k].features for k in ok_idx], index=ok_idx)
        if ref is not None:
            X = attach(X, ref[0], list(ref[0].index))
            tested = {str(rows[k]["sensor_family"]) for k in ok_idx if rows[k].get("sensor_family")}
            if ref[2] and tested - ref[2]:
                # the record's features are those sensors' (their noise, their saturation)
                warnings.warn(f"tests from sensor family {sorted(tested - ref[2])} read against a record of "
                              f"{sorted(ref[2])}: give commissioning tests of the same sensors", UserWarning, stacklevel=2)
        Xm = X.reindex(columns=locator.features).astype(float)
        pred = locator.predict(Xm)
        missing = [c for c in pcols if c not in pred.columns]
        if missing:
            raise ValueError(f"model {locator.source} returned no {missing} columns")
        P = pred[pcols].to_numpy(dtype=float)
        c1, p1, c2, p2 = _top2(P, classes)
        state = locator.predict_corner_state(X.reindex(columns=sorted(set(X.columns) | set(locator.features))))
        for j, k in enumerate(ok_idx):
            d = {"predicted_corner": c1[j], "p_predicted": p1[j], "second_corner": c2[j], "p_second": p2[j]}
            d.update({pc: P[j, i] for i, pc in enumerate(pcols)})
            flags = [rows[k].get("quality_flags")]
            if state is not None:
                d.update(state.loc[k].to_dict())
                flags.append(_impossible_dk(d))
            if ref is not None:  # NaN where the test or the record has no date
                days, flag = _age_flag(rows[k].get("recorded"), ref[3], cfg.reference_max_age_days)
                d["reference_age_days"] = np.nan if days is None else round(days, 1) + 0.0  # no -0.0
                flags.append(flag)
            if any(flags[1:]):
                d["quality_flags"] = "; ".join(x for x in flags if x)
            pred_cols[k] = d
    t2 = time.perf_counter()
    for k, d in pred_cols.items():
        rows[k].update(d)
    table = _order_columns(pd.DataFrame(rows), classes, locator.corner_state is not None)
    plots = {k: a.plot for k, a in enumerate(assessed) if a.plot is not None}
    return ScoreResult(table, plots, locator, classes, seconds={"assess": t1 - t0, "predict": t2 - t1},
                       reference=[] if ref is None else ref[1])


def _order_columns(df: pd.DataFrame, classes: list[str], with_state: bool) -> pd.DataFrame:
    head = ["file", "status", "reason", "predicted_corner", "p_predicted", "second_corner", "p_second"]
    head += [f"p_{c}" for c in classes]
    if with_state:
        head += [f"state_{c}" for c in CORNERS] + [f"dk_est_{c}" for c in CORNERS]
    head += ["quality_flags", "saturated_channels", "masked_channels", "n_features", "n_nan_features", "n_quality_nan"]
    for c in head:
        if c not in df.columns:
            df[c] = np.nan if c.startswith(("p_", "dk_est_", "n_")) else None
    for c in ("file", "status", "reason", "quality_flags", "saturated_channels", "masked_channels"):
        df[c] = df[c].fillna("").astype(str)
    rest = [c for c in df.columns if c not in head]
    return df[head + rest]


def score_paths(
    inputs: Sequence[str | os.PathLike],
    locator: Locator,
    cfg: ScoreConfig | None = None,
    *,
    features_cfg: FeatureConfig | Mapping | None = None,
    ingest_cfg: Any = None,
    work_dir: str | os.PathLike | None = None,
) -> ScoreResult:
    """Score measurement files and manifests with ``locator`` (no files written).

    Parameters
    ----------
    inputs : sequence of path-like
        Canonical measurements, manifests, or folders of measurements.
    locator : Locator
        From :func:`pipeline.scoring.locator.load_locator`.
    cfg : ScoreConfig, optional
    features_cfg : FeatureConfig or mapping, optional
        Recipe when the model carries none (``cfg.features``).
    ingest_cfg : IngestConfig or mapping, optional
        For manifests (default ``conf/ingest/default.yaml``).
    work_dir : path-like, optional
        Where manifests are ingested; default a temporary folder removed afterwards
        (the measurements are read before it goes).
    """
    cfg = cfg or ScoreConfig()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="screenwatch-score-") as tmp:
        items, ingests = expand_inputs(inputs, work_dir or tmp, ingest_cfg)
        refs, ref_ingests = expand_inputs(cfg.reference, Path(work_dir or tmp) / "reference", ingest_cfg)
        t1 = time.perf_counter()
        result = score_items(items, locator, cfg, features_cfg, reference=refs)
        ingests += ref_ingests
    result.ingests = ingests
    result.seconds = {"inputs": t1 - t0, **result.seconds, "total": time.perf_counter() - t0}
    return result


def summary(result: ScoreResult) -> dict[str, Any]:
    """JSON-ready counts, timings and the model of a scored batch."""
    t = result.table
    out: dict[str, Any] = {"model": result.locator.source, "n_files": int(len(t)), **result.counts(),
                           "n_failed": result.n_failed, "seconds": {k: round(v, 3) for k, v in result.seconds.items()}}  # fmt: skip
    if len(t) and "predicted_corner" in t:
        vc = t.loc[t["status"] == OK, "predicted_corner"].value_counts()
        out["predicted"] = {str(k): int(v) for k, v in vc.items()}
    if "plot_error" in t:
        out["n_plot_errors"] = int((t["plot_error"] != "").sum())
    if result.ingests:
        out["ingests"] = result.ingests
    if result.reference:
        out["reference"] = list(result.reference)
    return json.loads(json.dumps(out, default=str))
