"""The Section 4.3 sensitivity study: simulated sweeps, campaign comparisons, rankings.

Every study returns a :class:`StudyResult` of long tables:

``points``
    One row per feature and comparison point: a sweep point (simulation) or a
    repetition statistic ``min|mean|median|max`` (campaign, cold-vs-hot), with the
    feature value, baseline, Δf, Δ% and the per-point Eq. 36 sensitivity, plus a
    reason ``flag`` (see :mod:`pipeline.sensitivity.metrics`).
``features``
    One row per case and feature: ``avg_abs_pct`` (%), ``corr`` (−1…1; Eq. 35 γ for
    simulation, mean sign agreement for the campaign), ``corr_pct`` (= 100·corr),
    ``sens_abs`` (mean |Δf|/|Δk|, feature units per % fault), ``sens_signed`` (mean
    Δf/Δk), counts and a flag.
``bins``
    One row per case and each of the 23 Figure 80 bins — always all 23; a bin with
    no feature in the table gets NaN metrics and flag ``empty_bin``.
``cells``
    The same aggregation per report-table cell (phase × motion × direction × kind).
``issues``
    Cases that could not be computed (no baseline, missing configuration, …).

Bin aggregation rule (Section 4.3 / 4.3.3): Avg|Δ%| and sensitivity are the mean of
the absolute per-point values pooled over all features and points in the bin; the
correlation is the mean of the per-feature γ (simulation) or of the pooled ±1 sign
agreements (campaign).  Entries that are NaN under a stated rule are skipped and
counted (``n_pct``, ``n_sens``, ``n_corr``); a bin whose Avg|Δ%| has no valid entry
carries the most frequent point flag in ``flag`` (``dominant_flag`` always holds it);
nothing is ever ``inf``.

Simulation points: the sweep's rows grouped by ``dk`` (replicates at one ``dk`` are
averaged).  The baseline is the mean of the preset's ``sweep == "baseline"`` rows.
Avg|Δ%| and sensitivity use the fault points (``dk != 0``); Eq. 35 uses the whole
−25 … +25 % sweep including the zero-fault point (the baseline itself at Δk = 0, Δf = 0
when the sweep has no ``dk == 0`` row and ``include_baseline_point`` is true).

Peak alignment: a peak feature (``peakN.*``) at a point is set NaN with flag
``peak_misaligned`` when that peak's frequency differs from the baseline peak's by
more than ``peak_align_tol`` (relative), so peaks are only compared when they lie in
similar frequency ranges (Section 4.3.1).  ``None`` disables the check.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Sequence

import numpy as np
import pandas as pd

from pipeline.names import CORNERS
from pipeline.sensitivity import metrics as M
from pipeline.sensitivity.bins import BIN_IDS, feature_info, table_cells

#: The four experimental comparisons of Section 4 (faulty config, baseline config,
#: estimated stiffness change as a fraction, fault type).
DEFAULT_COMPARISONS: tuple[dict[str, Any], ...] = (
    {"faulty": 1, "baseline": 2, "dk": 0.10, "fault": "all", "isolator": "resatec"},
    {"faulty": 3, "baseline": 2, "dk": 0.10, "fault": "F2R", "isolator": "resatec"},
    {"faulty": 4, "baseline": 5, "dk": -0.22, "fault": "all", "isolator": "coil"},
    {"faulty": 7, "baseline": 5, "dk": -0.22, "fault": "F2R", "isolator": "coil"},
)
DEFAULT_STATS: tuple[str, ...] = ("min", "mean", "median", "max")
DEFAULT_WEIGHTS: dict[str, float] = {"magnitude": 1 / 3, "correlation": 1 / 3, "sensitivity": 1 / 3}

_SIM_CASE = ["preset", "fault"]
_CAMPAIGN_CASE = ["sensor_family", "condition", "comparison", "fault", "dk"]
_COLDHOT_CASE = ["sensor_family", "config"]


@dataclass
class StudyResult:
    """Long tables of one study (module docstring)."""

    kind: str
    case_cols: list[str]
    points: pd.DataFrame
    features: pd.DataFrame
    bins: pd.DataFrame
    cells: pd.DataFrame
    issues: pd.DataFrame = field(default_factory=lambda: pd.DataFrame(columns=["case", "reason", "detail"]))


@dataclass
class SensitivityResults:
    """Everything :func:`pipeline.sensitivity.report.write_reports` writes."""

    simulation: StudyResult | None = None
    campaign: StudyResult | None = None
    cold_hot: StudyResult | None = None
    ranking: pd.DataFrame | None = None
    bin_ranking: pd.DataFrame | None = None
    model_ranking: pd.DataFrame | None = None
    selection: pd.DataFrame | None = None
    config: dict[str, Any] = field(default_factory=dict)


# ----------------------------------------------------------------------------- helpers


def _feature_cols(table: pd.DataFrame) -> tuple[list[str], pd.DataFrame]:
    info = feature_info(table.columns)
    if info.empty:
        raise ValueError("table has no feature columns named '<phase>.<signal>.<feature>' "
                         "(e.g. 'start.F2R_z.peak1.freq', 'steady.F2R.orbit_angle')")
    return list(info["feature"]), info.set_index("feature")


def _matrix(df: pd.DataFrame, cols: list[str]) -> np.ndarray:
    """Float matrix of ``cols``; non-numeric entries become NaN."""
    sub = df[cols]
    bad = [c for c, dt in zip(cols, sub.dtypes) if dt.kind not in "iuf"]
    if bad:
        sub = sub.copy()
        for c in bad:
            sub[c] = pd.to_numeric(sub[c], errors="coerce")
    return sub.to_numpy(dtype=float, na_value=np.nan)


def _peak_freq_index(cols: list[str], info: pd.DataFrame) -> np.ndarray:
    """For each column the index of its peak's ``freq`` column, −1 when none."""
    pos = {c: i for i, c in enumerate(cols)}
    out = np.full(len(cols), -1, dtype=int)
    for i, c in enumerate(cols):
        if pd.notna(info.at[c, "peak"]):
            f = c.rsplit(".", 1)[0] + ".freq"
            out[i] = pos.get(f, -1)
    return out


def _misaligned(values: np.ndarray, base: np.ndarray, fidx: np.ndarray, tol: float | None) -> np.ndarray:
    """Boolean (n_points × n_features): peak moved out of its baseline frequency range."""
    mis = np.zeros(values.shape, dtype=bool)
    if tol is None:
        return mis
    has = fidx >= 0
    if not has.any():
        return mis
    fv = values[:, fidx[has]]
    fb = np.broadcast_to(base, values.shape)[:, fidx[has]]
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.abs(fv - fb) / np.abs(fb)
    mis[:, has] = np.isfinite(rel) & (rel > tol)
    return mis


def _nanstat(mat: np.ndarray, stat: str) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return {"min": np.nanmin, "mean": np.nanmean, "median": np.nanmedian, "max": np.nanmax}[stat](mat, axis=0)


def _rep_stats(mat: np.ndarray, stats: Sequence[str], min_reps: int) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised :func:`metrics.repetition_stats`: (n_stats × n_features), counts."""
    counts = np.isfinite(mat).sum(axis=0)
    if mat.shape[0] == 0:
        return np.full((len(stats), mat.shape[1]), np.nan), counts
    out = np.vstack([_nanstat(mat, s) for s in stats])
    out[:, (counts < max(min_reps, 1))] = np.nan
    return out, counts


def _case_str(prefix: str, keys: Mapping[str, Any]) -> str:
    return prefix + "/" + "/".join(str(v) for v in keys.values())


def _feature_rows(case: dict, cols, info, avg, corr, sens_abs, sens_signed, n_points, flags) -> pd.DataFrame:
    df = pd.DataFrame({
        "feature": cols,
        "avg_abs_pct": [a.value for a in avg],
        "corr": [c.value for c in corr],
        "sens_abs": [s.value for s in sens_abs],
        "sens_signed": [s.value for s in sens_signed],
        "n_points": n_points,
        "n_pct": [a.n for a in avg],
        "n_corr": [c.n for c in corr],
        "flag": flags,
    })
    df["corr_pct"] = 100.0 * df["corr"]
    meta = info.loc[cols, ["bin", "phase", "signal", "kind", "peak", "source", "motion", "direction", "corner"]]
    df = pd.concat([df.reset_index(drop=True), meta.reset_index(drop=True)], axis=1)
    for k, v in reversed(list(case.items())):
        df.insert(0, k, v)
    return df


def _points_frame(case: dict, cols, point_labels, dk_pct, V, B, D, P, S, F, A=None, in_fault=None) -> pd.DataFrame:
    npnt, nf = V.shape
    df = pd.DataFrame({
        "feature": np.tile(np.asarray(cols, dtype=object), npnt),
        "point": np.repeat(np.asarray(point_labels, dtype=object), nf),
        "dk_pct": np.repeat(np.asarray(dk_pct, dtype=float), nf),
        "value": V.ravel(),
        "baseline": np.broadcast_to(B, V.shape).ravel(),
        "delta": D.ravel(),
        "pct": P.ravel(),
        "sens": S.ravel(),
        "flag": F.ravel(),
    })
    df["agree"] = np.nan if A is None else A.ravel()
    df["in_fault"] = True if in_fault is None else np.repeat(np.asarray(in_fault, dtype=bool), nf)
    for k, v in reversed(list(case.items())):
        df.insert(0, k, v)
    return df


def _combine_flags(*flag_arrays) -> np.ndarray:
    out = np.asarray(flag_arrays[0], dtype=object).copy()
    for f in flag_arrays[1:]:
        f = np.asarray(f, dtype=object)
        out = np.where(out == M.OK, f, out)
    return out


def _aggregate(points: pd.DataFrame, features: pd.DataFrame, case_cols: list[str], keys: list[str],
               universe: pd.DataFrame, corr_source: str) -> pd.DataFrame:
    """Aggregate per-point / per-feature metrics to bins or table cells (module rule)."""
    if features.empty:
        return pd.DataFrame(columns=case_cols + ["case"] + keys)
    cases = features[case_cols + ["case"]].drop_duplicates()
    full = cases.merge(universe, how="cross")
    meta = features[["case", "feature"] + keys].drop_duplicates()
    p = points[points["in_fault"]].merge(meta, on=["case", "feature"], how="left")
    g = ["case"] + keys
    p = p.assign(abs_pct=p["pct"].abs(), abs_sens=p["sens"].abs())
    agg = p.groupby(g, dropna=False).agg(avg_abs_pct=("abs_pct", "mean"), n_pct=("abs_pct", "count"),
                                        sens_abs=("abs_sens", "mean"), n_sens=("abs_sens", "count"))
    if corr_source == "points":
        c = p.groupby(g, dropna=False).agg(corr=("agree", "mean"), n_corr=("agree", "count"))
    else:
        c = features.groupby(g, dropna=False).agg(corr=("corr", "mean"), n_corr=("corr", "count"))
    nfeat = features.groupby(g, dropna=False).agg(n_features=("feature", "nunique"))
    flags = p[p["flag"] != M.OK].groupby(g, dropna=False)["flag"].agg(lambda s: s.value_counts().index[0])
    out = full.merge(nfeat.reset_index(), on=g, how="left").merge(agg.reset_index(), on=g, how="left")
    out = out.merge(c.reset_index(), on=g, how="left").merge(flags.rename("dominant_flag").reset_index(), on=g, how="left")
    for k in ("n_features", "n_pct", "n_sens", "n_corr"):
        out[k] = out[k].fillna(0).astype(int)
    out["corr_pct"] = 100.0 * out["corr"]
    out["dominant_flag"] = out["dominant_flag"].fillna(M.OK)
    # flag: empty_bin without features; else the dominant point flag when no Avg|Δ%| value
    out["flag"] = np.where(out["n_features"] == 0, M.EMPTY_BIN,
                           np.where(out["n_pct"] == 0, out["dominant_flag"], M.OK))
    return out


def _add_pooled(res: StudyResult, by: list[str], label_col: str, prefix: str, corr_source: str,
                label: str | None = None) -> None:
    """Append to ``res.bins``/``res.cells`` the aggregation pooled over cases sharing ``by``.

    Pooled rows have ``pooled == True``; ``label_col`` holds ``label`` or the "+"-joined
    labels of the pooled cases (e.g. ``1vs2+4vs5``); other case columns become NaN.
    This is how the thesis's tables pool e.g. the Resatec and coil-spring "all
    isolators" comparisons into one row (Tables 11/12).
    """
    for attr in ("bins", "cells"):
        df = getattr(res, attr)
        if "pooled" not in df.columns:
            df["pooled"] = False
    if res.features.empty:
        return
    f = res.features
    lab = f.groupby(by, sort=False)[label_col].agg(lambda s: label or "+".join(dict.fromkeys(map(str, s))))
    others = [c for c in res.case_cols if c not in by and c != label_col]

    def relabel(df: pd.DataFrame) -> pd.DataFrame:
        df = df.drop(columns=[label_col]).merge(lab.rename(label_col).reset_index(), on=by, how="left")
        for c in others:
            df[c] = np.nan
        key = pd.Series(prefix, index=df.index)
        for c in by:
            key = key + "/" + df[c].astype(str)
        df["case"] = key + "/pooled"
        return df

    pf, pp = relabel(f), relabel(res.points)
    for attr, keys, uni in (("bins", ["bin"], _bins_universe()),
                            ("cells", ["phase", "motion", "direction", "kind"], _cells_universe())):
        extra = _aggregate(pp, pf, res.case_cols, keys, uni, corr_source)
        extra["pooled"] = True
        setattr(res, attr, pd.concat([getattr(res, attr), extra], ignore_index=True))


def _bins_universe() -> pd.DataFrame:
    return pd.DataFrame({"bin": list(BIN_IDS)})


def _cells_universe() -> pd.DataFrame:
    return pd.DataFrame(table_cells(), columns=["phase", "motion", "direction", "kind"])


def _finish(kind: str, case_cols: list[str], points: list[pd.DataFrame], feats: list[pd.DataFrame],
            issues: list[dict], corr_source: str) -> StudyResult:
    pts = pd.concat(points, ignore_index=True) if points else pd.DataFrame(columns=case_cols + ["case", "feature"])
    fts = pd.concat(feats, ignore_index=True) if feats else pd.DataFrame(columns=case_cols + ["case", "feature"])
    if not fts.empty:
        bins = _aggregate(pts, fts, case_cols, ["bin"], _bins_universe(), corr_source)
        cells = _aggregate(pts, fts, case_cols, ["phase", "motion", "direction", "kind"], _cells_universe(), corr_source)
    else:
        bins = pd.DataFrame(columns=case_cols + ["case", "bin"])
        cells = pd.DataFrame(columns=case_cols + ["case", "phase", "motion", "direction", "kind"])
    iss = pd.DataFrame(issues, columns=["case", "reason", "detail"])
    return StudyResult(kind, case_cols, pts, fts, bins, cells, iss)


# ------------------------------------------------------------------------- simulation


def simulation_study(table: pd.DataFrame, *, atol: float = M.BASELINE_ATOL, peak_align_tol: float | None = 0.4,
                     include_baseline_point: bool = True, presets: Iterable[str] | None = None,
                     sweeps: Iterable[str] | None = None) -> StudyResult:
    """Sensitivity of every feature to simulated stiffness sweeps (Section 4.3.1).

    Parameters
    ----------
    table : DataFrame
        One row per simulated run with metadata ``preset``, ``sweep`` (``baseline``,
        ``all`` or a corner), ``dk`` (fraction, −0.25 … 0.25) and feature columns.
    atol : float
        Zero-baseline tolerance (feature units).
    peak_align_tol : float or None
        Relative peak-frequency shift beyond which a peak is not compared.
    include_baseline_point : bool
        Add the baseline (Δk = 0, Δf = 0) to the Eq. 35 series when the sweep has no
        ``dk == 0`` row.
    presets, sweeps : optional filters (default: all present; sweeps in the order
        ``all, F1R, F1L, F2R, F2L``, then any others).

    Returns
    -------
    StudyResult
        Case columns ``preset`` and ``fault`` (the sweep name).
    """
    for col in ("preset", "sweep", "dk"):
        if col not in table.columns:
            raise ValueError(f"simulation table: missing metadata column {col!r}")
    table = table.reset_index(drop=True)
    cols, info = _feature_cols(table)
    fidx = _peak_freq_index(cols, info)
    XT = _matrix(table, cols)
    presets = list(dict.fromkeys(table["preset"])) if presets is None else list(presets)
    points, feats, issues = [], [], []
    for preset in presets:
        tp = table[table["preset"] == preset]
        base_rows = tp[tp["sweep"] == "baseline"]
        present = [s for s in dict.fromkeys(tp["sweep"]) if s != "baseline"]
        order = [s for s in ("all", *CORNERS) if s in present] + [s for s in present if s not in ("all", *CORNERS)]
        want = order if sweeps is None else [s for s in sweeps if s in present]
        if base_rows.empty:
            issues.append({"case": f"sim/{preset}", "reason": M.NO_BASELINE,
                           "detail": "no row with sweep == 'baseline'; preset skipped"})
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            base = np.nanmean(XT[base_rows.index], axis=0)
        for sweep in want:
            ts = tp[tp["sweep"] == sweep].copy()
            ts["dk"] = pd.to_numeric(ts["dk"], errors="coerce")
            if ts["dk"].isna().any():
                issues.append({"case": f"sim/{preset}/{sweep}", "reason": M.NAN_VALUE,
                               "detail": f"{int(ts['dk'].isna().sum())} rows with non-numeric dk dropped"})
                ts = ts[ts["dk"].notna()]
            if ts.empty:
                continue
            grp = ts.groupby("dk", sort=True)
            dks = np.array(sorted(grp.groups), dtype=float)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                V = np.vstack([np.nanmean(XT[grp.groups[d]], axis=0) for d in dks])
            dk_pct = 100.0 * dks
            case = {"preset": preset, "fault": sweep}
            case_id = _case_str("sim", case)
            pct, pflags = M.percent_difference(V, base, atol=atol)
            D = V - base
            mis = _misaligned(V, base, fidx, peak_align_tol)
            pct[mis] = np.nan
            D[mis] = np.nan
            S, sflags = M.sensitivity_ratio(D, dk_pct[:, None])
            flags = _combine_flags(np.where(mis, M.PEAK_MISALIGNED, M.OK), pflags, sflags)
            in_fault = dk_pct != 0
            # Eq. 35 series: whole sweep, plus the baseline point if absent
            X, Y = D, dk_pct
            if include_baseline_point and not (dk_pct == 0).any():
                X = np.vstack([np.zeros((1, len(cols))), D])
                X[0, ~np.isfinite(base)] = np.nan
                Y = np.concatenate([[0.0], dk_pct])
            avg, corr, sa, ss, fl = [], [], [], [], []
            for j in range(len(cols)):
                a = M.mean_abs(pct[in_fault, j], flags[in_fault, j])
                c = M.normalised_xcorr(X[:, j], Y)
                s_abs, s_sig = M.mean_sensitivity(D[in_fault, j], dk_pct[in_fault])
                avg.append(a), corr.append(c), sa.append(s_abs), ss.append(s_sig)
                fl.append(a.flag or c.flag or s_abs.flag)
            f = _feature_rows(case, cols, info, avg, corr, sa, ss, int(in_fault.sum()), fl)
            f.insert(len(case), "case", case_id)
            feats.append(f)
            p = _points_frame(case, cols, dk_pct, dk_pct, V, base, D, pct, S, flags, in_fault=in_fault)
            p.insert(len(case), "case", case_id)
            points.append(p)
    res = _finish("simulation", _SIM_CASE, points, feats, issues, corr_source="features")
    for attr in ("bins", "cells"):
        getattr(res, attr)["pooled"] = False
    return res


# --------------------------------------------------------------------------- campaign


def normalise_comparisons(comparisons) -> list[dict[str, Any]]:
    """Comparisons as dicts ``{faulty, baseline, dk, fault}``.

    Accepts dicts, ``(faulty, baseline, dk, fault)`` tuples, or ``(faulty, baseline)``
    pairs known from :data:`DEFAULT_COMPARISONS` (their Δk and fault type are looked up).
    """
    known = {(c["faulty"], c["baseline"]): c for c in DEFAULT_COMPARISONS}
    out = []
    for c in comparisons:
        if isinstance(c, Mapping):
            d = dict(c)
        else:
            c = tuple(c)
            if len(c) == 2:
                key = (int(c[0]), int(c[1]))
                if key not in known:
                    raise ValueError(f"comparison {key}: no stiffness change known; give (faulty, baseline, dk, fault)")
                d = dict(known[key])
            elif len(c) == 4:
                d = {"faulty": c[0], "baseline": c[1], "dk": c[2], "fault": c[3]}
            else:
                raise ValueError(f"comparison {c!r}: expected (faulty, baseline[, dk, fault])")
        for k in ("faulty", "baseline", "dk", "fault"):
            if k not in d:
                raise ValueError(f"comparison {d!r}: missing {k!r}")
        d["faulty"], d["baseline"], d["dk"] = int(d["faulty"]), int(d["baseline"]), float(d["dk"])
        if d["dk"] == 0:
            raise ValueError(f"comparison {d['faulty']} vs {d['baseline']}: dk must be non-zero")
        out.append(d)
    return out


def _campaign_meta(table: pd.DataFrame) -> pd.DataFrame:
    for col in ("config", "repetition"):
        if col not in table.columns:
            raise ValueError(f"campaign table: missing metadata column {col!r}")
    t = table.reset_index(drop=True)
    t["config"] = pd.to_numeric(t["config"], errors="coerce").astype("Int64")
    if "condition" not in t.columns:
        t["condition"] = "n/a"
    if "sensor_family" not in t.columns:
        t["sensor_family"] = "n/a"
    return t


def _compare(case: dict, case_id: str, cols, info, fidx, A_rows, B_rows, stats, min_reps, atol, tol, dk_pct):
    """Statistics of A (faulty / hot) against B (baseline / cold): points + feature rows."""
    SA, na = _rep_stats(A_rows, stats, min_reps)
    SB, nb = _rep_stats(B_rows, stats, min_reps)
    few = (na < max(min_reps, 1)) | (nb < max(min_reps, 1))
    pct, pflags = M.percent_difference(SA, SB, atol=atol)
    D = SA - SB
    # alignment on the mean statistic (or the first statistic)
    ref = list(stats).index("mean") if "mean" in stats else 0
    mis_row = _misaligned(SA[ref:ref + 1], SB[ref:ref + 1], fidx, tol)[0]
    mis = np.broadcast_to(mis_row, SA.shape)
    pct = np.where(mis, np.nan, pct)
    D = np.where(mis, np.nan, D)
    if dk_pct is not None:
        S, sflags = M.sensitivity_ratio(D, dk_pct)
        Ag, aflags = M.sign_agreement(D, dk_pct)
    else:
        S = np.full(D.shape, np.nan)
        sflags = np.full(D.shape, M.OK, dtype=object)
        Ag, aflags = None, np.full(D.shape, M.OK, dtype=object)
    flags = _combine_flags(np.broadcast_to(np.where(few, M.TOO_FEW_REPETITIONS, M.OK), SA.shape),
                           np.where(mis, M.PEAK_MISALIGNED, M.OK), pflags, sflags, aflags)
    avg, corr, sa, ss, fl = [], [], [], [], []
    for j in range(len(cols)):
        a = M.mean_abs(pct[:, j], flags[:, j])
        if dk_pct is not None:
            c = M.correlation_percentage(Ag[:, j], flags[:, j])
            c = M.MetricResult(c.value / 100.0, c.n, c.flag)
            s_abs, s_sig = M.mean_sensitivity(D[:, j], np.full(len(stats), dk_pct))
        else:
            c = s_abs = s_sig = M.MetricResult(float("nan"), 0, M.OK)
        corr.append(c), avg.append(a), sa.append(s_abs), ss.append(s_sig)
        fl.append(M.TOO_FEW_REPETITIONS if few[j] else (a.flag or c.flag or s_abs.flag))
    f = _feature_rows(case, cols, info, avg, corr, sa, ss, len(stats), fl)
    f.insert(len(case), "case", case_id)
    f["n_rep_a"], f["n_rep_b"] = na, nb
    dkp = np.full(len(stats), np.nan if dk_pct is None else dk_pct)
    p = _points_frame(case, cols, list(stats), dkp, SA, SB, D, pct, S, flags, A=Ag)
    p.insert(len(case), "case", case_id)
    return p, f


def campaign_study(table: pd.DataFrame, comparisons=DEFAULT_COMPARISONS, *, stats: Sequence[str] = DEFAULT_STATS,
                   min_repetitions: int = 3, atol: float = M.BASELINE_ATOL, peak_align_tol: float | None = 0.4,
                   families: Iterable[str] | None = None, conditions: Iterable[str] | None = None) -> StudyResult:
    """Experimental configuration comparisons (Section 4.3.2, Appendix O, Figure 115).

    For each sensor family, condition and comparison (faulty vs baseline configuration)
    the ``stats`` (min, mean, median, max) of each feature over the repetitions of both
    configurations are compared: Δ% and Δf per statistic, the sign agreement of Δf with
    the estimated Δk, and Δf/|Δk| (Eq. 36).

    Parameters
    ----------
    table : DataFrame
        One row per test with ``config`` (1–9), ``condition`` (cold/hot),
        ``repetition`` (1–5), ``sensor_family`` and feature columns.
    comparisons : sequence
        See :func:`normalise_comparisons`; default the thesis's 1 vs 2, 3 vs 2 (+10 %),
        4 vs 5, 7 vs 5 (−22 %).
    stats : sequence of str
        Repetition statistics compared.
    min_repetitions : int
        A configuration with fewer finite repetitions of a feature gives NaN for that
        feature (flag ``too_few_repetitions``); missing repetitions above that are
        tolerated (statistics over the ones present; counts in ``n_rep_a``/``n_rep_b``).
    atol, peak_align_tol : see :func:`simulation_study`.
    families, conditions : optional filters.

    Returns
    -------
    StudyResult
        Case columns ``sensor_family, condition, comparison ('1vs2'), fault, dk``.
    """
    t = _campaign_meta(table)
    cols, info = _feature_cols(t)
    fidx = _peak_freq_index(cols, info)
    XT = _matrix(t, cols)
    comps = normalise_comparisons(comparisons)
    families = list(dict.fromkeys(t["sensor_family"])) if families is None else list(families)
    conditions = list(dict.fromkeys(t["condition"])) if conditions is None else list(conditions)
    points, feats, issues = [], [], []
    for fam in families:
        for cond in conditions:
            tc = t[(t["sensor_family"] == fam) & (t["condition"] == cond)]
            for comp in comps:
                case = {"sensor_family": fam, "condition": cond, "comparison": f"{comp['faulty']}vs{comp['baseline']}",
                        "fault": comp["fault"], "dk": comp["dk"]}
                case_id = f"campaign/{fam}/{cond}/{case['comparison']}"
                A = tc[tc["config"] == comp["faulty"]]
                B = tc[tc["config"] == comp["baseline"]]
                missing = [str(c) for c, rows in ((comp["faulty"], A), (comp["baseline"], B)) if rows.empty]
                if missing:
                    issues.append({"case": case_id, "reason": "missing_config",
                                   "detail": f"no tests of config {', '.join(missing)}; comparison skipped"})
                    continue
                p, f = _compare(case, case_id, cols, info, fidx, XT[A.index], XT[B.index], stats, min_repetitions, atol,
                                peak_align_tol, 100.0 * comp["dk"])
                points.append(p), feats.append(f)
    res = _finish("campaign", _CAMPAIGN_CASE, points, feats, issues, corr_source="points")
    _add_pooled(res, ["sensor_family", "condition", "fault"], "comparison", "campaign", "points")
    return res


def cold_vs_hot(table: pd.DataFrame, *, configs: Iterable[int] | None = None, stats: Sequence[str] = DEFAULT_STATS,
                min_repetitions: int = 3, atol: float = M.BASELINE_ATOL, peak_align_tol: float | None = 0.4,
                cold: str = "cold", hot: str = "hot", families: Iterable[str] | None = None) -> StudyResult:
    """Influence of the test condition: hot against cold (Tables 13–15).

    For each sensor family and configuration the repetition statistics in the hot
    condition are compared with those in the cold condition (cold is the baseline);
    only Avg|Δ%| is meaningful (no stiffness change), correlation and sensitivity are
    NaN.  ``bins``/``cells`` hold one case per (family, config) plus a pooled case with
    ``config == "all"`` (all configurations' points pooled — the thesis's
    "Cold to Hot" row).
    """
    t = _campaign_meta(table)
    cols, info = _feature_cols(t)
    fidx = _peak_freq_index(cols, info)
    XT = _matrix(t, cols)
    families = list(dict.fromkeys(t["sensor_family"])) if families is None else list(families)
    points, feats, issues = [], [], []
    for fam in families:
        tf = t[t["sensor_family"] == fam]
        cfgs = sorted(int(c) for c in tf["config"].dropna().unique()) if configs is None else [int(c) for c in configs]
        for cfg in cfgs:
            case_id = f"coldhot/{fam}/{cfg}"
            A = tf[(tf["config"] == cfg) & (tf["condition"] == hot)]
            B = tf[(tf["config"] == cfg) & (tf["condition"] == cold)]
            if A.empty or B.empty:
                issues.append({"case": case_id, "reason": "missing_condition",
                               "detail": f"config {cfg} lacks {'hot' if A.empty else 'cold'} tests; skipped"})
                continue
            case = {"sensor_family": fam, "config": str(cfg)}
            p, f = _compare(case, case_id, cols, info, fidx, XT[A.index], XT[B.index], stats, min_repetitions, atol, peak_align_tol, None)
            points.append(p), feats.append(f)
    res = _finish("cold_hot", _COLDHOT_CASE, points, feats, issues, corr_source="features")
    _add_pooled(res, ["sensor_family"], "config", "coldhot", "features", label="all")
    return res


# ---------------------------------------------------------------------------- ranking


def _weights(weights: Mapping[str, float] | None) -> dict[str, float]:
    w = dict(DEFAULT_WEIGHTS if weights is None else weights)
    unknown = set(w) - set(DEFAULT_WEIGHTS)
    if unknown:
        raise ValueError(f"ranking weights: unknown criteria {sorted(unknown)}; expected {sorted(DEFAULT_WEIGHTS)}")
    w = {k: float(w.get(k, 0.0)) for k in DEFAULT_WEIGHTS}
    tot = sum(w.values())
    if tot <= 0 or any(v < 0 for v in w.values()):
        raise ValueError(f"ranking weights must be non-negative with a positive sum, got {w}")
    return {k: v / tot for k, v in w.items()}


def criterion_scores(per_feature_metrics: pd.DataFrame, weights: Mapping[str, float] | None = None) -> pd.DataFrame:
    """Per case and feature, the three criterion scores in [0, 1] and their weighted sum.

    Rule (documented ranking combination):

    * ``mag_score``  = percentile rank of Avg|Δ%| among the case's features;
    * ``corr_score`` = |corr| (|γ| of Eq. 35, or |mean sign agreement|) — a consistent
      negative correlation is as useful as a positive one (Section 4, criterion 2);
    * ``sens_score`` = percentile rank of mean |Δf|/|Δk| among the case's features **of
      the same kind** (sensitivities are in the feature's units, so only like kinds are
      compared);
    * ``score`` = Σ wᵢ·scoreᵢ with weights normalised to sum 1 (default equal).

    Percentile rank is ``rank(method="average") / n`` (largest value → 1).  A NaN
    criterion (zero baseline, too few points, …) scores 0.
    """
    w = _weights(weights)
    need = {"case", "feature", "kind", "avg_abs_pct", "corr", "sens_abs"}
    missing = need - set(per_feature_metrics.columns)
    if missing:
        raise ValueError(f"ranking: per-feature metrics lack columns {sorted(missing)}")
    m = per_feature_metrics.copy()
    m["mag_score"] = m.groupby("case")["avg_abs_pct"].rank(method="average", pct=True).fillna(0.0)
    m["corr_score"] = m["corr"].abs().fillna(0.0)
    m["sens_score"] = m.groupby(["case", "kind"])["sens_abs"].rank(method="average", pct=True).fillna(0.0)
    m["score"] = (w["magnitude"] * m["mag_score"] + w["correlation"] * m["corr_score"]
                  + w["sensitivity"] * m["sens_score"])
    return m


def ranking(per_feature_metrics: pd.DataFrame, weights: Mapping[str, float] | None = None) -> pd.DataFrame:
    """Rank features by the combined Section 4.3 criteria over all cases.

    Parameters
    ----------
    per_feature_metrics : DataFrame
        ``StudyResult.features`` of one or more studies (concatenate simulation and
        campaign tables to rank on both); needs ``case, feature, bin, kind,
        avg_abs_pct, corr, sens_abs``.
    weights : mapping, optional
        ``{magnitude, correlation, sensitivity}``; normalised to sum 1.

    Returns
    -------
    DataFrame
        One row per feature, sorted best first: ``rank, feature, bin, score`` — the
        mean over sources (the case-id prefix: ``sim``, ``campaign``) of the mean over
        that source's cases of :func:`criterion_scores`' score, so simulation and
        campaign weigh equally whatever their number of cases — ``score_<source>``,
        ``score_min`` (worst case),
        ``mag_score, corr_score, sens_score`` (means), ``avg_abs_pct, corr_mean,
        corr_sign_consistency`` (|mean sign of corr| over cases: 1 = the same sign
        everywhere), ``n_cases``.  Ties are broken by feature name.
    """
    m = criterion_scores(per_feature_metrics, weights)
    if "bin" not in m.columns:
        m["bin"] = [None] * len(m)
    m["source"] = m["case"].astype(str).str.split("/").str[0]
    g = m.groupby("feature", sort=True)
    per_source = m.groupby(["feature", "source"])["score"].mean().unstack("source")
    out = pd.DataFrame({
        "bin": g["bin"].first(),
        "kind": g["kind"].first(),
        "score": per_source.mean(axis=1),
        "score_min": g["score"].min(),
        "mag_score": g["mag_score"].mean(),
        "corr_score": g["corr_score"].mean(),
        "sens_score": g["sens_score"].mean(),
        "avg_abs_pct": g["avg_abs_pct"].mean(),
        "corr_mean": g["corr"].mean(),
        "corr_sign_consistency": g["corr"].agg(lambda s: abs(np.sign(s.dropna()).mean()) if s.notna().any() else np.nan),
        "n_cases": g["case"].nunique(),
    })
    for src in per_source.columns:
        out[f"score_{src}"] = per_source[src]
    out = out.reset_index()
    out = out.sort_values(["score", "feature"], ascending=[False, True], kind="mergesort").reset_index(drop=True)
    out.insert(0, "rank", np.arange(1, len(out) + 1))
    return out


def rank_bins(feature_ranking: pd.DataFrame) -> pd.DataFrame:
    """Rank the 23 bins by the mean score of their features (empty bins last, NaN).

    Returns ``rank, bin, score, n_features, best_feature, best_score, flag``.
    """
    rows = []
    for b in BIN_IDS:
        fb = feature_ranking[feature_ranking["bin"] == b]
        if fb.empty:
            rows.append({"bin": b, "score": np.nan, "n_features": 0, "best_feature": None, "best_score": np.nan,
                         "flag": M.EMPTY_BIN})
        else:
            best = fb.sort_values(["score", "feature"], ascending=[False, True]).iloc[0]
            rows.append({"bin": b, "score": fb["score"].mean(), "n_features": len(fb),
                         "best_feature": best["feature"], "best_score": best["score"], "flag": M.OK})
    out = pd.DataFrame(rows)
    out = out.sort_values(["score", "bin"], ascending=[False, True], na_position="last", kind="mergesort")
    out = out.reset_index(drop=True)
    out.insert(0, "rank", np.arange(1, len(out) + 1))
    return out


def model_ranking(training_table: pd.DataFrame, *, label: str = "fault_corner", group: str | None = "group",
                  features: Sequence[str] | None = None, n_splits: int = 3, n_repeats: int = 3, seed: int = 0,
                  mi_neighbors: int = 3, max_rows: int | None = 5000, scoring: str = "balanced_accuracy",
                  estimator=None) -> pd.DataFrame:
    """Model-based feature ranking: mutual information and grouped permutation importance.

    Parameters
    ----------
    training_table : DataFrame
        Features plus the ``label`` column and (for grouped CV) the ``group`` column.
    label, group : column names; ``group=None`` or a missing/one-valued group column
        falls back to stratified K-fold.
    features : feature columns (default: all parseable ones).
    n_splits : CV folds (capped by the number of groups / smallest class).
    n_repeats : permutation repeats per fold.
    seed : seeds subsampling, MI and permutations.
    mi_neighbors : k of the MI estimator.
    max_rows : subsample this many rows first (seeded), ``None`` for all.
    scoring : scikit-learn scorer for permutation importance.
    estimator : scikit-learn classifier, scored with sklearn's
        ``permutation_importance`` and ``scoring``.  Default (``None``): median-impute →
        standardise → multinomial logistic regression, with the permutation importance
        computed in closed form on the linear logits (same definition — drop in
        balanced accuracy when one column of the held-out fold is permuted — but
        ~100× faster than re-scoring the pipeline; ``scoring`` is then balanced
        accuracy).

    Returns
    -------
    DataFrame
        ``model_rank, feature, bin, mi (nats), mi_rank, perm_mean, perm_std
        (score drop), perm_rank, n_valid, flag`` — ``model_rank`` orders by the mean of
        ``mi_rank`` and ``perm_rank``.  Columns with no finite value get NaN and flag
        ``nan_value``; constant columns get MI 0 and importance 0.
    """
    from sklearn.base import clone
    from sklearn.feature_selection import mutual_info_classif
    from sklearn.impute import SimpleImputer
    from sklearn.inspection import permutation_importance
    from sklearn.model_selection import GroupKFold, StratifiedKFold

    if label not in training_table.columns:
        raise ValueError(f"training table: missing label column {label!r}")
    t = training_table[training_table[label].notna()]
    if max_rows is not None and len(t) > max_rows:
        t = t.sample(n=int(max_rows), random_state=seed)
    cols = list(features) if features is not None else list(feature_info(t.columns)["feature"])
    if not cols:
        raise ValueError("training table: no feature columns")
    X_all = _matrix(t, cols)
    y = t[label].astype(str).to_numpy()
    n_valid = np.isfinite(X_all).sum(axis=0)
    usable = n_valid > 0
    ucols = [c for c, u in zip(cols, usable) if u]
    X = X_all[:, usable]
    if len(np.unique(y)) < 2:
        raise ValueError(f"training table: label {label!r} has fewer than 2 classes")
    Xi = SimpleImputer(strategy="median").fit_transform(X)
    mi = mutual_info_classif(Xi, y, discrete_features=False, n_neighbors=mi_neighbors, random_state=seed)

    groups = t[group].to_numpy() if (group is not None and group in t.columns) else None
    if groups is not None and len(pd.unique(groups)) >= 2:
        k = max(2, min(n_splits, len(pd.unique(groups))))
        splits = list(GroupKFold(n_splits=k).split(X, y, groups))
    else:
        min_class = int(pd.Series(y).value_counts().min())
        k = max(2, min(n_splits, min_class))
        splits = list(StratifiedKFold(n_splits=k, shuffle=True, random_state=seed).split(X, y))
    imps = []
    for i, (tr, te) in enumerate(splits):
        if len(np.unique(y[tr])) < 2:
            continue
        if estimator is None:
            imps.append(_linear_permutation_importance(X[tr], y[tr], X[te], y[te], n_repeats, seed + i))
        else:
            e = clone(estimator).fit(X[tr], y[tr])
            r = permutation_importance(e, X[te], y[te], n_repeats=n_repeats, random_state=seed + i, scoring=scoring)
            imps.append(r.importances)
    if imps:
        allimp = np.hstack(imps)
        perm_mean, perm_std = allimp.mean(axis=1), allimp.std(axis=1)
    else:
        perm_mean = perm_std = np.full(len(ucols), np.nan)
    out = pd.DataFrame({"feature": cols, "mi": np.nan, "perm_mean": np.nan, "perm_std": np.nan,
                        "n_valid": n_valid, "flag": np.where(usable, M.OK, M.NAN_VALUE)})
    out.loc[usable, "mi"] = mi
    out.loc[usable, "perm_mean"] = perm_mean
    out.loc[usable, "perm_std"] = perm_std
    info = feature_info(cols).set_index("feature")
    out["bin"] = [info["bin"].get(c) if c in info.index else None for c in cols]
    out["mi_rank"] = out["mi"].rank(ascending=False, method="min", na_option="bottom").astype(int)
    out["perm_rank"] = out["perm_mean"].rank(ascending=False, method="min", na_option="bottom").astype(int)
    out["_m"] = (out["mi_rank"] + out["perm_rank"]) / 2.0
    out = out.sort_values(["_m", "feature"], kind="mergesort").drop(columns="_m").reset_index(drop=True)
    out.insert(0, "model_rank", np.arange(1, len(out) + 1))
    return out[["model_rank", "feature", "bin", "mi", "mi_rank", "perm_mean", "perm_std", "perm_rank", "n_valid", "flag"]]


def _balanced_accuracy(y_true: np.ndarray, y_pred: np.ndarray, classes: np.ndarray) -> np.ndarray:
    """Balanced accuracy per column of ``y_pred`` (n_samples × n_trials) of class indices."""
    recalls = []
    for c in range(len(classes)):
        m = y_true == c
        if m.any():
            recalls.append((y_pred[m] == c).mean(axis=0))
    return np.mean(recalls, axis=0)


def _linear_permutation_importance(Xtr, ytr, Xte, yte, n_repeats: int, seed: int) -> np.ndarray:
    """Permutation importance of impute → scale → logistic regression, in closed form.

    Imputation and scaling act column-wise, so permuting a raw column equals permuting
    the transformed one; the logits then change by ``(z[perm] − z) ⊗ W[:, j]``.
    Returns (n_features × n_repeats) drops in balanced accuracy.
    """
    from sklearn.impute import SimpleImputer
    from sklearn.linear_model import LogisticRegression
    from sklearn.preprocessing import StandardScaler

    imp = SimpleImputer(strategy="median", keep_empty_features=True).fit(Xtr)
    sc = StandardScaler().fit(imp.transform(Xtr))
    Ztr, Zte = sc.transform(imp.transform(Xtr)), sc.transform(imp.transform(Xte))
    lr = LogisticRegression(max_iter=1000).fit(Ztr, ytr)
    classes = lr.classes_
    cidx = {c: i for i, c in enumerate(classes)}
    yt = np.array([cidx.get(v, -1) for v in yte])
    W = lr.coef_ if len(classes) > 2 else np.vstack([-lr.coef_[0] / 2, lr.coef_[0] / 2])
    b = lr.intercept_ if len(classes) > 2 else np.array([-lr.intercept_[0] / 2, lr.intercept_[0] / 2])
    logits = Zte @ W.T + b
    base = _balanced_accuracy(yt, logits.argmax(axis=1)[:, None], classes)[0]
    rng = np.random.default_rng(seed)
    n, nf = Zte.shape
    perms = np.stack([rng.permutation(n) for _ in range(n_repeats)], axis=1)  # n × R
    out = np.empty((nf, n_repeats))
    for j in range(nf):
        dz = Zte[perms, j] - Zte[:, j][:, None]                               # n × R
        lg = logits[:, None, :] + dz[:, :, None] * W[:, j][None, None, :]     # n × R × C
        out[j] = base - _balanced_accuracy(yt, lg.argmax(axis=2), classes)
    return out


def selection_table(feature_ranking: pd.DataFrame | None, model_rank: pd.DataFrame | None) -> pd.DataFrame:
    """The feature-selection table the classifiers read: both rankings side by side.

    Columns ``feature, bin, sensitivity_rank, sensitivity_score, model_rank, mi,
    perm_mean, combined_rank``.  ``combined_rank`` orders by the mean of the two ranks;
    a feature absent from one ranking takes that ranking's worst rank + 1.
    """
    parts = []
    if feature_ranking is not None and not feature_ranking.empty:
        parts.append(feature_ranking[["feature", "bin", "rank", "score"]].rename(
            columns={"rank": "sensitivity_rank", "score": "sensitivity_score"}))
    if model_rank is not None and not model_rank.empty:
        parts.append(model_rank[["feature", "bin", "model_rank", "mi", "perm_mean"]])
    if not parts:
        return pd.DataFrame(columns=["combined_rank", "feature", "bin", "sensitivity_rank", "sensitivity_score",
                                     "model_rank", "mi", "perm_mean"])
    out = parts[0]
    if len(parts) == 2:
        out = out.merge(parts[1], on="feature", how="outer", suffixes=("", "_m"))
        out["bin"] = out["bin"].fillna(out.pop("bin_m"))
    for c in ("sensitivity_rank", "model_rank"):
        if c not in out.columns:
            out[c] = np.nan
        worst = out[c].max()
        out[c + "_filled"] = out[c].fillna((0 if pd.isna(worst) else worst) + 1)
    out["_m"] = (out["sensitivity_rank_filled"] + out["model_rank_filled"]) / 2.0
    out = out.sort_values(["_m", "feature"], kind="mergesort").reset_index(drop=True)
    out = out.drop(columns=["_m", "sensitivity_rank_filled", "model_rank_filled"])
    out.insert(0, "combined_rank", np.arange(1, len(out) + 1))
    for c in ("sensitivity_score", "mi", "perm_mean"):
        if c not in out.columns:
            out[c] = np.nan
    return out[["combined_rank", "feature", "bin", "sensitivity_rank", "sensitivity_score", "model_rank", "mi",
                "perm_mean"]]


# ---------------------------------------------------------------------------- driver


def run_study(cfg: Mapping[str, Any] | None = None, *, sim_table: pd.DataFrame | None = None,
              campaign_table: pd.DataFrame | None = None,
              training_table: pd.DataFrame | None = None) -> SensitivityResults:
    """Run every study whose input is given, with the knobs of ``conf/sensitivity``.

    ``cfg`` is the ``sensitivity`` config node (a mapping; OmegaConf works) — see
    ``conf/sensitivity/default.yaml``; missing keys take the defaults of the functions.
    """
    cfg = _plain(cfg or {})
    common = {"atol": float(cfg.get("baseline_atol", M.BASELINE_ATOL)),
              "peak_align_tol": cfg.get("peak_align_tol", 0.4)}
    camp = {"stats": tuple(cfg.get("stats", DEFAULT_STATS)),
            "min_repetitions": int(cfg.get("min_repetitions", 3)), **common}
    res = SensitivityResults(config=cfg)
    ranked = []
    if sim_table is not None:
        res.simulation = simulation_study(sim_table, include_baseline_point=bool(cfg.get("include_baseline_point", True)),
                                          **common)
        ranked.append(res.simulation.features)
    if campaign_table is not None:
        res.campaign = campaign_study(campaign_table, cfg.get("comparisons", DEFAULT_COMPARISONS), **camp)
        res.cold_hot = cold_vs_hot(campaign_table, configs=cfg.get("cold_hot_configs"), **camp)
        ranked.append(res.campaign.features)
    rcfg = cfg.get("ranking", {}) or {}
    sources = rcfg.get("sources", ["simulation", "campaign"])
    use = []
    if res.simulation is not None and "simulation" in sources:
        use.append(res.simulation.features)
    if res.campaign is not None and "campaign" in sources:
        use.append(res.campaign.features)
    use = [u for u in use if not u.empty]
    if use:
        res.ranking = ranking(pd.concat(use, ignore_index=True), rcfg.get("weights"))
        res.bin_ranking = rank_bins(res.ranking)
    if training_table is not None:
        mcfg = dict(cfg.get("model_ranking", {}) or {})
        res.model_ranking = model_ranking(training_table, **mcfg)
    res.selection = selection_table(res.ranking, res.model_ranking)
    return res


def _plain(cfg) -> dict:
    try:
        from omegaconf import DictConfig, OmegaConf

        if isinstance(cfg, DictConfig):
            return OmegaConf.to_container(cfg, resolve=True)  # type: ignore[return-value]
    except ImportError:  # pragma: no cover
        pass
    return dict(cfg)
