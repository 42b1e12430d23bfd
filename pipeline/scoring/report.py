"""Outputs of a scored batch: predictions table, Markdown/HTML report, one PNG per file.

Every file is written atomically (:mod:`pipeline.io.atomic`).
"""

from __future__ import annotations

import html
import json
import os
import re
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from pipeline.io.atomic import atomic_path, write_text
from pipeline.names import CORNERS
from pipeline.scoring.config import ScoreConfig
from pipeline.scoring.score import ERROR, OK, SKIPPED, UNSCORABLE, ScoreResult, summary
from pipeline.plotting import pyplot

PLOTS_DIR = "plots"
STATUS_COLOURS = {OK: "#2b8a3e", UNSCORABLE: "#e67700", ERROR: "#c92a2a", SKIPPED: "#868e96"}


def _slug(text: str, n: int = 60) -> str:
    stem = Path(str(text).split(";")[0]).stem or "file"
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", stem)[:n].strip("._") or "file"


def plot_name(k: int, file: str) -> str:
    """``plots/<k>_<stem>.png`` for row ``k`` (1-based in the name)."""
    return f"{PLOTS_DIR}/{k + 1:03d}_{_slug(file)}.png"


class _Plotter:
    """One figure, its artists made once and updated per file.

    Building axes, ticks and text layouts is what makes a matplotlib PNG slow (about
    0.5 s each here); updating the data of existing artists and saving costs a fraction.
    No log axes (their mathtext tick labels are slow): the PSD is drawn as log10.
    """

    PHASE_COLOURS = {"start": "#1c7ed6", "stop": "#e8590c", "steady": "#2b8a3e"}
    SHADE = {"start": "#d0ebff", "steady": "#d3f9d8", "stop": "#ffe3e3"}

    def __init__(self, classes: list[str], phases: tuple[str, ...] = ("start", "stop")) -> None:
        plt = pyplot()

        self.plt = plt
        self.classes = list(classes)
        fig, (ax_p, ax_f, ax_r) = plt.subplots(1, 3, figsize=(12.0, 3.3), gridspec_kw={"width_ratios": [1.0, 1.5, 1.2]})
        fig.subplots_adjust(left=0.05, right=0.985, bottom=0.27, top=0.84, wspace=0.28)
        self.fig, self.axes = fig, (ax_p, ax_f, ax_r)
        n = len(self.classes)
        # 1. probabilities
        self.bars = ax_p.barh(range(n), np.zeros(n), color="#a5d8ff")
        ax_p.set_yticks(range(n), self.classes, fontsize=8)
        ax_p.invert_yaxis()
        ax_p.set_xlim(0, 1)
        ax_p.set_xlabel("probability", fontsize=8)
        ax_p.tick_params(labelsize=7)
        self.values = [ax_p.text(0.02, i, "", va="center", fontsize=7) for i in range(n)]
        self.p_title = ax_p.set_title("", fontsize=9)
        self.states = ax_p.text(0.0, -0.42, "", transform=ax_p.transAxes, fontsize=7)
        self.reason = fig.text(0.01, 0.55, "", fontsize=7, va="center")
        # 2. PSD
        self.psd, self.pk = {}, {}
        for ph in phases:
            c = self.PHASE_COLOURS.get(ph)
            (self.psd[ph],) = ax_f.plot([], [], lw=1, color=c, label=ph)
            (self.pk[ph],) = ax_f.plot([], [], "o", ms=4, color=c)
        ax_f.legend(fontsize=7, loc="upper right")
        self.f_title = ax_f.set_title("", fontsize=9)
        ax_f.set_xlabel("Hz", fontsize=8)
        ax_f.set_ylabel("log10 PSD [mm²/Hz]", fontsize=8)
        ax_f.tick_params(labelsize=7)
        self.f_msg = ax_f.text(0.02, 0.05, "", transform=ax_f.transAxes, fontsize=7, color=STATUS_COLOURS[UNSCORABLE])
        # 3. speed
        (self.rpm,) = ax_r.plot([], [], lw=1, color="k")
        self.spans, self.span_txt = {}, {}
        for ph in ("start", "steady", "stop"):
            self.spans[ph] = ax_r.axvspan(0, 0, color=self.SHADE[ph], lw=0, visible=False)
            self.span_txt[ph] = ax_r.text(0, 0.02, ph, transform=ax_r.get_xaxis_transform(), ha="center", fontsize=7,
                                          visible=False)  # fmt: skip
        ax_r.set_title("speed", fontsize=9)
        ax_r.set_xlabel("s", fontsize=8)
        ax_r.set_ylabel("rpm", fontsize=8)
        ax_r.tick_params(labelsize=7)
        self.title = fig.suptitle("", fontsize=9)
        from matplotlib.ticker import MaxNLocator

        for ax in (ax_f, ax_r):  # fewer tick labels: text is the cost of a draw
            ax.xaxis.set_major_locator(MaxNLocator(6))
            ax.yaxis.set_major_locator(MaxNLocator(5))

    def close(self) -> None:
        self.plt.close(self.fig)

    def draw(self, row: pd.Series, data: dict[str, Any], classes: list[str], path: Path) -> Path:
        ax_p, ax_f, ax_r = self.axes
        status = row["status"]
        colour = STATUS_COLOURS.get(status, "k")
        # 1. class probabilities (or why there are none)
        ok = status == OK
        ax_p.set_visible(ok)
        self.reason.set_visible(not ok)
        if ok:
            p = np.array([float(row[f"p_{c}"]) for c in self.classes])
            for i, (b, v) in enumerate(zip(self.bars, p)):
                b.set_width(v)
                b.set_color("#1c7ed6" if self.classes[i] == row["predicted_corner"] else "#a5d8ff")
                self.values[i].set_text(f"{v:.2f}")
                self.values[i].set_x(min(v + 0.02, 0.85))
            self.p_title.set_text(f"predicted {row['predicted_corner']} ({float(row['p_predicted']):.2f})")
            self.p_title.set_color(colour)
            states = [f"{c} {row.get(f'state_{c}')} ({float(row.get(f'dk_est_{c}')):+.2f})" for c in CORNERS
                      if isinstance(row.get(f"state_{c}"), str)]  # fmt: skip
            self.states.set_text("Δk: " + ",  ".join(states[:2]) + "\n      " + ",  ".join(states[2:]) if states else "")
        else:
            self.reason.set_text(f"{status}:\n" + _wrap(str(row["reason"]), 44))
            self.reason.set_color(colour)
        # 2. displacement PSD of one signal, per phase, with the kept peaks
        lost, lo, hi = [], np.inf, -np.inf
        for ph, line in self.psd.items():
            f_p = data.get("psd", {}).get(ph)
            pk = data.get("peaks", {}).get(ph)
            if f_p is None or not np.any(f_p[1] > 0):
                line.set_data([], [])
                self.pk[ph].set_data([], [])
                if pk is not None and not isinstance(pk, tuple):
                    lost.append(f"{ph}: {pk}")
                continue
            f, P = f_p
            with np.errstate(divide="ignore"):
                y = np.log10(np.where(P > 0, P, np.nan))
                good = np.isfinite(pk[0]) & (pk[1] > 0)
                line.set_data(f, y)
                self.pk[ph].set_data(pk[0][good], np.log10(pk[1][good]))
            lo, hi = min(lo, np.nanmin(y)), max(hi, np.nanmax(y))
            ax_f.set_xlim(float(f[0]), float(f[-1]))
        if np.isfinite(lo):
            ax_f.set_ylim(max(lo, hi - 8.0) - 0.3, hi + 0.5)  # 8 decades are plenty
        self.f_title.set_text(f"displacement PSD {data.get('signal', '')}" if data.get("psd") else "no PSD")
        self.f_msg.set_text(_wrap("; ".join(lost), 60))
        # 3. speed and phases
        t_rpm = data.get("rpm")
        if t_rpm is not None:
            t, rpm = t_rpm
            self.rpm.set_data(t, rpm)
            ax_r.set_xlim(0, float(t[-1]) if len(t) else 1.0)
            finite = np.asarray(rpm, dtype=float)[np.isfinite(rpm)]
            top = max(float(finite.max()), 1.0) if finite.size else 1.0   # an all-NaN speed has no scale
            ax_r.set_ylim(-0.05 * top, 1.08 * top)
        else:
            self.rpm.set_data([], [])
        phases = data.get("phases") or {}
        for ph, patch in self.spans.items():
            span = phases.get(ph)
            vis = span is not None
            patch.set_visible(vis)
            self.span_txt[ph].set_visible(vis)
            if vis:
                patch.set_x(span[0])
                patch.set_width(span[1] - span[0])
                self.span_txt[ph].set_x(0.5 * (span[0] + span[1]))
        flags = str(row.get("quality_flags") or "")
        self.title.set_text(_shorten(str(row["file"]), 110) + (f"   [{_shorten(flags, 60)}]" if flags else ""))
        with atomic_path(path) as tmp:
            self.fig.savefig(tmp, dpi=80, format="png")
        return path


def _wrap(text: str, width: int) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width)[:10])


def _shorten(text: str, n: int) -> str:
    return text if len(text) <= n else "…" + text[-(n - 1):]


def _plot_chunk(args) -> tuple[dict[int, str], dict[int, str]]:
    rows, datas, classes, phases, out = args
    p = _Plotter(classes, phases)
    done: dict[int, str] = {}
    failed: dict[int, str] = {}
    try:
        for k, row in rows.items():
            rel = plot_name(k, row["file"])
            try:
                p.draw(row, datas[k], classes, Path(out) / rel)
            except Exception as exc:  # noqa: BLE001 - a picture must not cost the batch its predictions
                failed[k] = f"{type(exc).__name__}: {exc}"
                p.close()
                p = _Plotter(classes, phases)   # the failed draw may have left the figure half set
                continue
            done[k] = rel
    finally:
        p.close()
    return done, failed


def write_plots(result: ScoreResult, out_dir: str | os.PathLike, workers: int = 1,
                failed: dict[int, str] | None = None) -> dict[int, str]:
    """One PNG per row that has plot data; returns ``{row: relative path}``.

    ``workers`` > 1 (0: one per CPU) draws in that many processes.  A row whose plot
    fails gets no PNG; its error goes into ``failed`` (``{row: message}``) when given.
    """
    out = Path(out_dir)
    keys = sorted(result.plots)
    phases = tuple(dict.fromkeys(ph for d in result.plots.values() for ph in d.get("peaks", {}))) or ("start", "stop")
    workers = workers or os.cpu_count() or 1
    n = max(1, min(workers, len(keys) // 8))  # a process pays off only for a handful of plots
    chunks = [keys[j::n] for j in range(n)]
    jobs = [({k: result.table.iloc[k] for k in ch}, {k: result.plots[k] for k in ch}, result.classes, phases, str(out))
            for ch in chunks if ch]  # fmt: skip
    done: dict[int, str] = {}
    bad: dict[int, str] = {}
    if len(jobs) > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=len(jobs)) as pool:
            for d, f in pool.map(_plot_chunk, jobs):
                done.update(d)
                bad.update(f)
    elif jobs:
        done, bad = _plot_chunk(jobs[0])
    if failed is not None:
        failed.update(bad)
    keep = {Path(v).name for v in done.values()}
    for old in (out / PLOTS_DIR).glob("[0-9][0-9][0-9]_*.png"):  # a previous, longer batch's
        if old.name not in keep:
            old.unlink(missing_ok=True)
    return done


def _fmt(v: Any, digits: int = 2) -> str:
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return ""
    if isinstance(v, (float, np.floating)):
        return f"{v:.{digits}f}"
    return str(v)


def _md_cell(v: Any) -> str:
    return _fmt(v).replace("|", "\\|").replace("\n", " ")


def _summary_columns(result: ScoreResult) -> list[tuple[str, str]]:
    cols = [("file", "file"), ("status", "status"), ("predicted_corner", "predicted"), ("p_predicted", "p"),
            ("second_corner", "2nd"), ("p_second", "p 2nd")]  # fmt: skip
    if result.locator.corner_state is not None:
        cols += [(f"state_{c}", c) for c in CORNERS]
    if "true_fault_corner" in result.table:
        cols.append(("true_fault_corner", "true"))
    cols += [("quality_flags", "quality flags"), ("reason", "reason")]
    return cols


def to_markdown(result: ScoreResult, plots: dict[int, str]) -> str:
    s = summary(result)
    t = result.table
    lines = ["# Scoring report", "", f"Model: `{result.locator.source}`  ",
             f"Files: {s['n_files']} — ok {s['ok']}, unscorable {s['unscorable']}, error {s['error']}, skipped {s['skipped']}  ",
             f"Time: {s['seconds'].get('total', 0):.1f} s scoring"
             + (f" + {s['seconds']['report']:.1f} s report" if "report" in s["seconds"] else ""), ""]  # fmt: skip
    if s.get("reference"):
        lines += [f"Read against the commissioning record of {len(s['reference'])} test(s): "
                  + ", ".join(f"`{f}`" for f in s["reference"]), ""]
    if s.get("predicted"):
        lines += ["Predicted corners: " + ", ".join(f"{k} × {v}" for k, v in s["predicted"].items()), ""]
    cols = _summary_columns(result)
    lines += ["| # | " + " | ".join(h for _, h in cols) + " |", "|---|" + "---|" * len(cols)]
    for k, row in t.iterrows():
        cells = []
        for c, _ in cols:
            v = row.get(c)
            if c == "file":
                v = f"[{_md_cell(v)}](#file-{k + 1})" if k in plots else _md_cell(v)
                cells.append(v)
            else:
                cells.append(_md_cell(v))
        lines.append(f"| {k + 1} | " + " | ".join(cells) + " |")
    if plots:
        lines += ["", "## Files", ""]
        for k in sorted(plots):
            row = t.iloc[k]
            lines += [f'<a id="file-{k + 1}"></a>', f"### {k + 1}. `{row['file']}` — {row['status']}", "",
                      f"![{_md_cell(row['file'])}]({plots[k]})", ""]  # fmt: skip
    return "\n".join(lines) + "\n"


def to_html(result: ScoreResult, plots: dict[int, str]) -> str:
    s = summary(result)
    t = result.table
    e = html.escape
    cols = _summary_columns(result)
    out = ["<!doctype html><html><head><meta charset='utf-8'><title>screenwatch scoring report</title>",
           "<style>body{font-family:sans-serif;margin:1.5em}table{border-collapse:collapse;font-size:12px}"
           "td,th{border:1px solid #ccc;padding:2px 6px;text-align:left}th{background:#f1f3f5}"
           "img{max-width:100%;border:1px solid #eee}</style></head><body>",
           "<h1>Scoring report</h1>", f"<p>Model: <code>{e(result.locator.source)}</code><br>",
           f"Files: {s['n_files']} — ok {s['ok']}, unscorable {s['unscorable']}, error {s['error']}, skipped {s['skipped']}<br>",
           f"Time: {s['seconds'].get('total', 0):.1f} s"
           + ("<br>Read against the commissioning record of: " + ", ".join(f"<code>{e(f)}</code>" for f in s["reference"])
              if s.get("reference") else "") + "</p>",
           "<table><tr><th>#</th>" + "".join(f"<th>{e(h)}</th>" for _, h in cols) + "</tr>"]  # fmt: skip
    for k, row in t.iterrows():
        cells = []
        for c, _ in cols:
            v = e(_fmt(row.get(c)))
            if c == "file" and k in plots:
                v = f"<a href='#file-{k + 1}'>{v}</a>"
            if c == "status":
                v = f"<b style='color:{STATUS_COLOURS.get(row['status'], '#000')}'>{v}</b>"
            cells.append(f"<td>{v}</td>")
        out.append(f"<tr><td>{k + 1}</td>{''.join(cells)}</tr>")
    out.append("</table>")
    for k in sorted(plots):
        row = t.iloc[k]
        out.append(f"<h3 id='file-{k + 1}'>{k + 1}. <code>{e(str(row['file']))}</code> — {e(row['status'])}</h3>"
                   f"<img src='{e(plots[k])}' loading='lazy' alt='{e(str(row['file']))}'>")  # fmt: skip
    out.append("</body></html>")
    return "\n".join(out) + "\n"


def write_outputs(result: ScoreResult, out_dir: str | os.PathLike, cfg: ScoreConfig | None = None) -> dict[str, str]:
    """Write ``predictions.csv``/``.parquet``, plots, ``report.md``/``.html`` and ``summary.json``.

    Returns
    -------
    dict
        Kind -> path written.
    """
    import time

    cfg = cfg or ScoreConfig()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    failed: dict[int, str] = {}
    plots = write_plots(result, out, cfg.workers, failed=failed)
    table = result.table.copy()
    table["plot_png"] = [plots.get(k, "") for k in range(len(table))]
    table["plot_error"] = [failed.get(k, "") for k in range(len(table))]
    result.table = table
    paths: dict[str, str] = {}
    with atomic_path(out / "predictions.csv") as tmp:
        table.to_csv(tmp, index=False)
    paths["csv"] = str(out / "predictions.csv")
    pq_table = table.copy()
    for c in pq_table.columns:  # mixed object columns (numbers + None) -> text for Arrow
        if pq_table[c].dtype == object:
            pq_table[c] = pq_table[c].map(lambda v: None if v is None or (isinstance(v, float) and np.isnan(v)) else str(v))
    with atomic_path(out / "predictions.parquet") as tmp:
        pq_table.to_parquet(tmp, index=False)
    paths["parquet"] = str(out / "predictions.parquet")
    result.seconds["report"] = time.perf_counter() - t0
    for fmt, render in (("md", to_markdown), ("html", to_html)):
        if fmt in cfg.report:
            paths[fmt] = str(write_text(out / f"report.{fmt}", render(result, plots)))
        else:   # an earlier batch's report beside these predictions would be read as theirs
            (out / f"report.{fmt}").unlink(missing_ok=True)
    result.seconds["report"] = time.perf_counter() - t0
    paths["summary"] = str(write_text(out / "summary.json", json.dumps(summary(result), indent=2)))
    paths["plots"] = str(out / PLOTS_DIR)
    return paths
