"""Reports of the sensitivity study: CSV tables, ``metrics.json``, plots, ``report.md``.

:func:`write_reports` writes, all atomically, under ``out_dir`` (default
``reports/sensitivity/``):

Long tables (one row per case × feature / bin / cell)
    ``sim_features.csv, sim_bins.csv, sim_cells.csv``, ``campaign_*.csv``,
    ``coldhot_*.csv``, ``issues.csv``.
Tables in the thesis layouts
    ``sim_orbit_<preset>.csv`` (Table 9), ``sim_psd_<z|x>_<preset>.csv`` (Table 10),
    ``campaign_orbit_<family>.csv`` (Table 12; 23/24 for Dysinet/IFM),
    ``campaign_psd_<z|x>_<family>.csv`` (Table 11; 25/26 for Dysinet/IFM),
    ``coldhot_orbit_<family>.csv`` (Table 13), ``coldhot_psd_start_<family>.csv``
    (Table 14), ``coldhot_psd_stop_<family>.csv`` (Table 15).
Rankings
    ``ranking.csv`` (features, combined criteria), ``bin_ranking.csv``,
    ``model_ranking.csv`` (MI + permutation importance), ``feature_selection.csv``
    (both side by side — what the classifiers' feature selection reads).
Plots
    ``box_<sim|campaign_<family>>_<start|stop>.png`` (Figures 81–84) and
    ``sim_vs_campaign.png``.
``metrics.json`` (headline numbers for ``dvc metrics show``) and ``report.md``.

:data:`DVC_METRICS` and :data:`DVC_PLOTS` name the files to declare in ``dvc.yaml``.
"""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path
from typing import Any, Iterable

import numpy as np
import pandas as pd

from pipeline.io.atomic import atomic_path, write_text
from pipeline.sensitivity.bins import (BINS, DIRECTION_MOTIONS, KIND_LABELS, MOTION_LABELS, ORBIT_KINDS,
                                       PSD_KINDS)
from pipeline.sensitivity.study import SensitivityResults, StudyResult
from pipeline.plotting import pyplot

#: Files for ``dvc.yaml``: ``metrics:`` and ``plots:`` (CSV plots give x/y columns).
DVC_METRICS: tuple[str, ...] = ("metrics.json",)
DVC_PLOTS: dict[str, dict[str, str] | None] = {
    "bin_ranking.csv": {"x": "bin", "y": "score"},
    "ranking.csv": {"x": "rank", "y": "score"},
    "sim_vs_campaign.png": None,
}

METRIC_LABELS: dict[str, str] = {"avg_abs_pct": "Avg|Δ%|", "corr_pct": "% corr.", "sens_abs": "Δfeat./% fault"}
PHASE_LABELS: dict[str, str] = {"start": "Starts", "steady": "Steady operation", "stop": "Coast downs"}
FAULT_ORDER: tuple[str, ...] = ("all", "F1R", "F1L", "F2R", "F2L")


# --------------------------------------------------------------------------- layouts


def _ordered(values: Iterable, order: Iterable) -> list:
    vals = list(dict.fromkeys(values))
    order = list(order)
    return [v for v in order if v in vals] + [v for v in vals if v not in order]


def _col_specs(phase: str, direction: str) -> list[tuple[str, str, str]]:
    """``(motion, kind, column label)`` for a table's columns."""
    if phase == "steady":
        return [("orbit", k, KIND_LABELS[k]) for k in ORBIT_KINDS]
    return [(m, k, f"{MOTION_LABELS[m]}: {KIND_LABELS[k]}") for m in DIRECTION_MOTIONS[direction] for k in PSD_KINDS]


def layout_table(cells: pd.DataFrame, *, phases: Iterable[str], direction: str, row_keys: list[str],
                 metrics: Iterable[str] = ("avg_abs_pct", "corr_pct", "sens_abs")) -> pd.DataFrame:
    """A thesis-layout table from study ``cells``.

    Rows: phase × metric × ``row_keys`` values (e.g. ``fault`` for Tables 9/10,
    ``condition, fault`` for Tables 11/12, ``config`` for Tables 13–15); columns:
    orbit kinds (steady) or motion × PSD kind for ``direction`` (z: sensor, pitching,
    rolling; x: sensor, yawing).  Values: Avg|Δ%| in %, % corr. in %, Δfeat./% fault
    in feature units per % fault.  Missing cells are NaN.
    """
    phases = list(phases)
    rows = []
    for phase in phases:
        specs = _col_specs(phase, direction)
        sub = cells[cells["phase"] == phase]
        if phase != "steady":
            sub = sub[sub["direction"] == direction]
        if sub.empty:
            continue
        combos = sub[row_keys].drop_duplicates()
        if "fault" in row_keys:
            combos = combos.assign(_o=combos["fault"].map(lambda f: FAULT_ORDER.index(f) if f in FAULT_ORDER else 99))
            combos = combos.sort_values([k for k in row_keys if k != "fault"] + ["_o"], kind="mergesort").drop(columns="_o")
        idx = sub.set_index(row_keys + ["motion", "kind"])
        for metric in metrics:
            for _, combo in combos.iterrows():
                key = tuple(combo[k] for k in row_keys)
                row: dict[str, Any] = {"phase": PHASE_LABELS[phase], "metric": METRIC_LABELS[metric]}
                row.update({k: combo[k] for k in row_keys})
                for motion, kind, label in specs:
                    try:
                        v = idx.loc[key + (motion, kind), metric]
                        v = float(v.iloc[0]) if isinstance(v, pd.Series) else float(v)
                    except KeyError:
                        v = float("nan")
                    row[label] = v
                rows.append(row)
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------ I/O


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", str(name))


def _write_csv(path: Path, df: pd.DataFrame, written: list[Path]) -> None:
    with atomic_path(path) as tmp:
        df.to_csv(tmp, index=False)
    written.append(path)


def _save_fig(fig, path: Path, written: list[Path]) -> None:
    import matplotlib.pyplot as plt

    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=120, bbox_inches="tight")
    plt.close(fig)
    written.append(path)


def _fmt(v: Any, metric: str | None = None) -> str:
    if isinstance(v, (float, np.floating)):
        if not math.isfinite(v):
            return "–"
        if metric in ("Avg|Δ%|", "% corr."):
            return f"{v:.1f}%"
        return f"{v:.4g}"
    return "" if v is None else str(v)


def markdown_table(df: pd.DataFrame, max_rows: int | None = None) -> str:
    """A GitHub-flavoured Markdown table; rows with a ``metric`` column format by metric."""
    if df is None or df.empty:
        return "_(no rows)_\n"
    d = df if max_rows is None else df.head(max_rows)
    cols = [str(c) for c in d.columns]
    lines = ["| " + " | ".join(c.replace("|", "\\|") for c in cols) + " |",
             "|" + "|".join("---" for _ in cols) + "|"]
    for _, r in d.iterrows():
        metric = r.get("metric") if "metric" in d.columns else None
        cells = [_fmt(r[c], metric).replace("|", "\\|") for c in d.columns]
        lines.append("| " + " | ".join(cells) + " |")
    more = "" if max_rows is None or len(df) <= max_rows else f"\n_({len(df) - max_rows} more rows in the CSV)_\n"
    return "\n".join(lines) + "\n" + more


def _json_safe(obj):
    if isinstance(obj, dict):
        return {str(k): _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return None if not math.isfinite(float(obj)) else float(obj)
    return obj


# ----------------------------------------------------------------------------- plots


def box_plot(points: pd.DataFrame, features: pd.DataFrame, phase: str, group_col: str, title: str,
             min_features: int = 4):
    """Figures 81–84: box-and-whisker of |Δ%| per PSD kind of the sensor measurements.

    Boxes show quartiles, whiskers 1.5 IQR, fliers as dots, the mean as an ``x``
    (as in the thesis).  One box per value of ``group_col`` (fault type, or condition
    and fault) within each kind; kinds with fewer than ``min_features`` features are
    left out (Section 4.3.3 1b).  Returns the figure, or ``None`` when nothing to plot.
    """
    plt = pyplot()

    meta = features[["case", "feature", "phase", "motion", "kind"]].drop_duplicates()
    p = points[points["in_fault"]].merge(meta, on=["case", "feature"], how="inner")
    p = p[(p["phase"] == phase) & (p["motion"] == "sensor") & np.isfinite(p["pct"].astype(float))]
    if p.empty:
        return None
    groups = _ordered(p[group_col], FAULT_ORDER)
    kinds = [k for k in PSD_KINDS if p.loc[p["kind"] == k, "feature"].nunique() >= min_features]
    if not kinds:
        return None
    cmap = plt.get_cmap("tab10")
    fig, ax = plt.subplots(figsize=(min(14, max(7, 0.5 * len(kinds) * len(groups))), 4.8))
    width = 0.8 / len(groups)
    handles = []
    for gi, g in enumerate(groups):
        data, pos = [], []
        for ki, k in enumerate(kinds):
            v = p.loc[(p["kind"] == k) & (p[group_col] == g), "pct"].abs().to_numpy(dtype=float)
            data.append(v if v.size else np.array([np.nan]))
            pos.append(ki + (gi - (len(groups) - 1) / 2) * width)
        bp = ax.boxplot(data, positions=pos, widths=width * 0.85, patch_artist=True, showmeans=True,
                        meanprops={"marker": "x", "markeredgecolor": "black", "markersize": 6},
                        flierprops={"marker": ".", "markersize": 3, "alpha": 0.6},
                        medianprops={"color": "black"})
        for b in bp["boxes"]:
            b.set_facecolor(cmap(gi % 10))
            b.set_alpha(0.75)
        handles.append(bp["boxes"][0])
    ax.set_xticks(range(len(kinds)))
    ax.set_xticklabels([KIND_LABELS[k] for k in kinds])
    ax.set_ylabel("Feature absolute percentage difference |Δ%|")
    ax.set_title(title)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(handles, [("All isolators" if g == "all" else f"{g} isolator") if group_col == "fault" else str(g)
                        for g in groups], loc="upper left", fontsize=8, title=group_col.replace("_", " "))
    return fig


def sim_vs_campaign_plot(sim: StudyResult | None, campaign: StudyResult | None, family: str | None = None):
    """Per bin, simulated vs campaign Avg|Δ%| and % corr., for all-isolator and F2R faults.

    Simulation: mean over presets of the bin values for sweep ``all`` / ``F2R``.
    Campaign: pooled comparisons (e.g. 1vs2+4vs5) of ``family`` (default the first
    present, ICP when present), one bar per condition.  Returns the figure or ``None``.
    """
    plt = pyplot()

    if sim is None or campaign is None or sim.bins.empty or campaign.bins.empty:
        return None
    cb = campaign.bins[campaign.bins["pooled"]]
    fams = list(dict.fromkeys(cb["sensor_family"]))
    if not fams:
        return None
    fam = family if family in fams else ("ICP" if "ICP" in fams else fams[0])
    cb = cb[cb["sensor_family"] == fam]
    bins = [b for b, _ in BINS]
    faults = [f for f in ("all", "F2R") if f in set(sim.bins["fault"]) or f in set(cb["fault"])]
    conds = list(dict.fromkeys(cb["condition"]))
    series = [("Simulation", None)] + [(f"Campaign {fam} {c}", c) for c in conds]
    fig, axes = plt.subplots(2, max(1, len(faults)), figsize=(7 * max(1, len(faults)), 11), sharey=True, squeeze=False)
    cmap = plt.get_cmap("tab10")
    y = np.arange(len(bins))
    h = 0.8 / len(series)
    for j, fault in enumerate(faults):
        for i, (metric, xlabel) in enumerate((("avg_abs_pct", "Avg|Δ%| (%, log scale)"), ("corr_pct", "% corr."))):
            ax = axes[i, j]
            for si, (name, cond) in enumerate(series):
                if cond is None:
                    src = sim.bins[sim.bins["fault"] == fault].groupby("bin")[metric].mean()
                else:
                    src = cb[(cb["fault"] == fault) & (cb["condition"] == cond)].set_index("bin")[metric]
                vals = np.array([float(src.get(b, np.nan)) for b in bins])
                ax.barh(y + (si - (len(series) - 1) / 2) * h, vals, height=h, color=cmap(si), label=name)
            if metric == "avg_abs_pct":
                ax.set_xscale("log")
            else:
                ax.set_xlim(-100, 100)
                ax.axvline(0, color="black", lw=0.6)
            ax.set_xlabel(xlabel)
            ax.grid(axis="x", alpha=0.3)
            ax.set_title(("All isolators" if fault == "all" else f"{fault} isolator") + f" — {METRIC_LABELS[metric]}")
    for ax in axes[:, 0]:
        ax.set_yticks(y)
        ax.set_yticklabels(bins, fontsize=8)
    axes[0, 0].set_ylim(len(bins) - 0.5, -0.5)  # shared y: first bin on top, set once
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.suptitle("Simulated vs campaign feature changes per Figure 80 bin")
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.legend(handles, labels, loc="upper center", ncol=len(series), fontsize=9, bbox_to_anchor=(0.5, 0.965))
    return fig


# ---------------------------------------------------------------------------- writer


def headline_metrics(results: SensitivityResults) -> dict[str, Any]:
    """A few headline numbers (nested dict of numbers; NaN → null) for ``dvc metrics show``."""
    out: dict[str, Any] = {}
    sim = results.simulation
    if sim is not None and not sim.features.empty:
        f = sim.features
        d: dict[str, Any] = {"n_cases": int(f["case"].nunique()), "n_features": int(f["feature"].nunique())}
        for fault in ("all", "F2R"):
            ff = f[f["fault"] == fault]
            if not ff.empty:
                d[f"{fault}.mean_avg_abs_pct"] = float(ff["avg_abs_pct"].mean())
                d[f"{fault}.frac_abs_corr_ge_0.7"] = float((ff["corr"].abs() >= 0.7).mean())
        d["n_nan_points"] = int(sim.points["pct"].isna().sum())
        out["simulation"] = d
    camp = results.campaign
    if camp is not None and not camp.features.empty:
        f = camp.features
        d = {"n_cases": int(f["case"].nunique()), "n_features": int(f["feature"].nunique())}
        for (cond, fault), ff in f.groupby(["condition", "fault"]):
            d[f"{cond}.{fault}.mean_avg_abs_pct"] = float(ff["avg_abs_pct"].mean())
            d[f"{cond}.{fault}.mean_corr_pct"] = float(ff["corr_pct"].mean())
        d["n_too_few_repetitions"] = int((f["flag"] == "too_few_repetitions").sum())
        out["campaign"] = d
    ch = results.cold_hot
    if ch is not None and not ch.features.empty:
        out["cold_hot"] = {"mean_avg_abs_pct": float(ch.features["avg_abs_pct"].mean())}
    if results.ranking is not None and not results.ranking.empty:
        r = results.ranking
        out["ranking"] = {"n_features": int(len(r)), "top_score": float(r["score"].iloc[0]),
                          "top10_mean_score": float(r["score"].head(10).mean())}
    if results.bin_ranking is not None and not results.bin_ranking.empty:
        out.setdefault("ranking", {})["n_bins_nonempty"] = int((results.bin_ranking["n_features"] > 0).sum())
    if results.model_ranking is not None and not results.model_ranking.empty:
        m = results.model_ranking
        out["model"] = {"max_mi": float(m["mi"].max()), "max_perm_importance": float(m["perm_mean"].max())}
    n_issues = sum(len(s.issues) for s in (sim, camp, ch) if s is not None)
    out["n_issues"] = int(n_issues)
    return _json_safe(out)


def _study_csvs(prefix: str, s: StudyResult, out: Path, written: list[Path]) -> None:
    _write_csv(out / f"{prefix}_features.csv", s.features, written)
    _write_csv(out / f"{prefix}_bins.csv", s.bins, written)
    _write_csv(out / f"{prefix}_cells.csv", s.cells, written)


def write_reports(results: SensitivityResults, out_dir: str | os.PathLike, *, box_min_features: int = 4,
                  top_n: int = 25) -> list[Path]:
    """Write every report file of the study under ``out_dir`` (module docstring).

    Parameters
    ----------
    results : SensitivityResults
        From :func:`pipeline.sensitivity.study.run_study` (or assembled by hand; any
        part may be ``None``).
    out_dir : path
        Created if needed.  Every file is written atomically.
    box_min_features : int
        Minimum features of a kind for it to get a box (thesis: 4).
    top_n : int
        Rows of the rankings shown in ``report.md`` (CSVs hold all).

    Returns
    -------
    list of Path
        The files written.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    md: list[str] = ["# Feature sensitivity study\n",
                     "Reproduces thesis Section 4.3 (Avg|Δ%|, correlation, sensitivity Δfeat./% fault per Figure 80 "
                     "bin) and ranks features. Avg|Δ%| and % corr. in %; Δfeat./% fault in the feature's units per "
                     "% stiffness change. `–` = no valid value under a stated rule (see the `flag` columns).\n"]
    md.append("## Headline numbers\n\n```json\n" + json.dumps(headline_metrics(results), indent=2) + "\n```\n")

    sim, camp, ch = results.simulation, results.campaign, results.cold_hot
    layouts: list[tuple[str, str, pd.DataFrame]] = []
    if sim is not None and not sim.features.empty:
        _study_csvs("sim", sim, out, written)
        for preset in dict.fromkeys(sim.cells["preset"]):
            c = sim.cells[sim.cells["preset"] == preset]
            layouts.append((f"sim_orbit_{_safe(preset)}.csv", f"Simulation, preset `{preset}`: steady orbit "
                            "features (layout of Table 9)", layout_table(c, phases=["steady"], direction="zx",
                                                                          row_keys=["fault"])))
            for d in ("z", "x"):
                layouts.append((f"sim_psd_{d}_{_safe(preset)}.csv", f"Simulation, preset `{preset}`: start and "
                                f"coast-down PSD features, {d} direction (layout of Table 10)",
                                layout_table(c, phases=["start", "stop"], direction=d, row_keys=["fault"])))
    thesis_no = {"ICP": ("12", "11"), "Dysinet": ("23", "25"), "IFM": ("24", "26")}
    if camp is not None and not camp.features.empty:
        _study_csvs("campaign", camp, out, written)
        pooled = camp.cells[camp.cells["pooled"]]
        for fam in dict.fromkeys(pooled["sensor_family"]):
            c = pooled[pooled["sensor_family"] == fam]
            to, tp = thesis_no.get(fam, ("12", "11"))
            layouts.append((f"campaign_orbit_{_safe(fam)}.csv", f"Campaign, {fam} sensors: steady orbit features "
                            f"(layout of Table {to})", layout_table(c, phases=["steady"], direction="zx",
                                                                     row_keys=["condition", "fault"])))
            for d in ("z", "x"):
                layouts.append((f"campaign_psd_{d}_{_safe(fam)}.csv", f"Campaign, {fam} sensors: start and coast-down "
                                f"PSD features, {d} response (layout of Table {tp})",
                                layout_table(c, phases=["start", "stop"], direction=d,
                                             row_keys=["condition", "fault"])))
    if ch is not None and not ch.features.empty:
        _study_csvs("coldhot", ch, out, written)
        for fam in dict.fromkeys(ch.cells["sensor_family"]):
            c = ch.cells[ch.cells["sensor_family"] == fam]
            kw = dict(row_keys=["config"], metrics=("avg_abs_pct",))
            layouts.append((f"coldhot_orbit_{_safe(fam)}.csv", f"Cold → hot, {fam} sensors: orbit features "
                            "(layout of Table 13; `all` = configurations pooled)",
                            layout_table(c, phases=["steady"], direction="zx", **kw)))
            for ph, tn in (("start", "14"), ("stop", "15")):
                layouts.append((f"coldhot_psd_{ph}_{_safe(fam)}.csv", f"Cold → hot, {fam} sensors: {ph} PSD "
                                f"features, z (layout of Table {tn})",
                                layout_table(c, phases=[ph], direction="z", **kw)))
    issues = pd.concat([s.issues for s in (sim, camp, ch) if s is not None and not s.issues.empty]
                       or [pd.DataFrame(columns=["case", "reason", "detail"])], ignore_index=True)
    _write_csv(out / "issues.csv", issues, written)

    for name, title, df in layouts:
        _write_csv(out / name, df, written)
        md.append(f"## {title}\n\nFile: `{name}`\n\n" + markdown_table(df) + "\n")

    if results.ranking is not None:
        _write_csv(out / "ranking.csv", results.ranking, written)
        w = (results.config.get("ranking", {}) or {}).get("weights") if results.config else None
        md.append("## Feature ranking (combined criteria)\n\n"
                  "score = w_mag·pct-rank(Avg|Δ%|) + w_corr·|corr| + w_sens·pct-rank(Δfeat./% fault within the "
                  f"feature kind), per case; averaged over each source's cases, then over sources (simulation and "
                  f"campaign weigh equally); weights {w or 'equal (1/3 each)'}.\n\n"
                  + markdown_table(results.ranking[["rank", "feature", "bin", "score", "score_min", "mag_score",
                                                    "corr_score", "sens_score", "corr_sign_consistency",
                                                    "n_cases"]], top_n) + "\n")
    if results.bin_ranking is not None:
        _write_csv(out / "bin_ranking.csv", results.bin_ranking, written)
        md.append("## Bin ranking\n\n" + markdown_table(results.bin_ranking) + "\n")
    if results.model_ranking is not None:
        _write_csv(out / "model_ranking.csv", results.model_ranking, written)
        md.append("## Model-based ranking (mutual information, grouped permutation importance)\n\n"
                  + markdown_table(results.model_ranking, top_n) + "\n")
    if results.selection is not None:
        _write_csv(out / "feature_selection.csv", results.selection, written)
        md.append("## Feature-selection table (both rankings)\n\n" + markdown_table(results.selection, top_n) + "\n")

    figs: list[tuple[str, str]] = []
    if sim is not None and not sim.features.empty:
        for ph, fig_no in (("start", 81), ("stop", 83)):
            fig = box_plot(sim.points, sim.features, ph, "fault",
                           f"Simulated {'startup' if ph == 'start' else 'coast down'} features, sensor measurements "
                           f"(cf. Figure {fig_no})", box_min_features)
            if fig is not None:
                name = f"box_sim_{ph}.png"
                _save_fig(fig, out / name, written)
                figs.append((name, f"Simulated {ph} (Figure {fig_no} style)"))
    if camp is not None and not camp.features.empty:
        for fam in dict.fromkeys(camp.features["sensor_family"]):
            pts = camp.points[camp.points["sensor_family"] == fam].copy()
            fts = camp.features[camp.features["sensor_family"] == fam]
            pts["condition_fault"] = pts["condition"].astype(str) + " / " + pts["fault"].astype(str)
            for ph, fig_no in (("start", 82), ("stop", 84)):
                fig = box_plot(pts, fts, ph, "condition_fault",
                               f"{fam} sensor {'startup' if ph == 'start' else 'coast down'} features "
                               f"(cf. Figure {fig_no})", box_min_features)
                if fig is not None:
                    name = f"box_campaign_{_safe(fam)}_{ph}.png"
                    _save_fig(fig, out / name, written)
                    figs.append((name, f"Campaign {fam} {ph} (Figure {fig_no} style)"))
    fig = sim_vs_campaign_plot(sim, camp)
    if fig is not None:
        _save_fig(fig, out / "sim_vs_campaign.png", written)
        figs.append(("sim_vs_campaign.png", "Simulated vs campaign per bin"))
    if figs:
        md.append("## Plots\n\n" + "\n".join(f"![{t}]({n})" for n, t in figs) + "\n")
    if not issues.empty:
        md.append("## Issues\n\n" + markdown_table(issues) + "\n")

    metrics_path = out / "metrics.json"
    write_text(metrics_path, json.dumps(headline_metrics(results), indent=2, sort_keys=True) + "\n")
    written.append(metrics_path)
    report_path = out / "report.md"
    write_text(report_path, "\n".join(md))
    written.append(report_path)
    return written


def _flatten(d: dict, prefix: str = "") -> dict[str, float]:
    out: dict[str, float] = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flatten(v, key + "."))
        elif isinstance(v, (int, float)) and not isinstance(v, bool) and v is not None and math.isfinite(v):
            out[key] = float(v)
    return out


def log_to_mlflow(out_dir: str | os.PathLike, run: Any = None, *, artifact_path: str = "sensitivity") -> dict[str, float]:
    """Log ``metrics.json`` (flattened, e.g. ``simulation.all.mean_avg_abs_pct``) and every
    file under ``out_dir`` as artifacts to an MLflow run.

    Parameters
    ----------
    out_dir : path written by :func:`write_reports`.
    run : ``mlflow.ActiveRun``, a run id, or ``None`` for the active run (a new run is
        started — and ended — in the current experiment when none is active).
    artifact_path : artifact sub-folder.

    Returns
    -------
    dict
        The metrics logged.
    """
    import mlflow

    out = Path(out_dir)
    mpath = out / "metrics.json"
    metrics = _flatten(json.loads(mpath.read_text())) if mpath.exists() else {}
    # MLflow metric names: alphanumerics, _ - . / and space
    metrics = {re.sub(r"[^A-Za-z0-9_./ -]", "_", k): v for k, v in metrics.items()}
    run_id = getattr(getattr(run, "info", None), "run_id", None) or (run if isinstance(run, str) else None)
    if run_id is not None:
        from mlflow.entities import Metric
        from mlflow.tracking import MlflowClient

        client = MlflowClient()
        import time

        now = int(time.time() * 1000)
        if metrics:
            client.log_batch(run_id, metrics=[Metric(k, v, now, 0) for k, v in metrics.items()])
        client.log_artifacts(run_id, str(out), artifact_path=artifact_path)
        return metrics
    started = mlflow.active_run() is None
    if started:
        mlflow.start_run(run_name="sensitivity")
    try:
        if metrics:
            mlflow.log_metrics(metrics)
        mlflow.log_artifacts(str(out), artifact_path=artifact_path)
    finally:
        if started:
            mlflow.end_run()
    return metrics
