"""The generalisation benchmark's page (``afofc bench``): its figures from bench.csv's rows (success per arm, the
distributions of the worst steady RMS error, the worst whole-run chatter share and the worst rate ratio) and
report.html with the summary and the failures. Reads rows (dicts of CSV cells); knows nothing of the study."""

from __future__ import annotations

import html
import math
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from afofc_drake.pages.plots import _save
from afofc_drake.pages.report import page, write_page
from afofc_drake.results.files import (
    BENCH_CHATTER_FIGURE,
    BENCH_CSV,
    BENCH_FAILURES,
    BENCH_RATE_FIGURE,
    BENCH_RMS_FIGURE,
    BENCH_SPEC,
    BENCH_SUCCESS_FIGURE,
    BENCH_SUMMARY_CSV,
    BENCH_SUMMARY_MD,
    REPORT_FILE,
)


def _number(cell) -> float:
    try:
        return float(cell)
    except (TypeError, ValueError):
        return math.nan


def _groups(rows: list[dict]) -> tuple[list[str], list[str]]:
    """The arms, and the conditions (controller | sensors | error), in their first order."""
    arms = list(dict.fromkeys(r["arm"] for r in rows))
    conditions = list(dict.fromkeys(f"{r['controller']} | {r['sensors']} | {r['error']}" for r in rows))
    return arms, conditions


def _condition(r: dict) -> str:
    return f"{r['controller']} | {r['sensors']} | {r['error']}"


def plot_success(rows: list[dict], path) -> Path:
    """Success rate [%] per arm, one bar per condition."""
    arms, conditions = _groups(rows)
    fig = Figure(figsize=(max(6.0, 1.2 * len(arms) * max(1, len(conditions)) / 2), 3.8))
    ax = fig.add_subplot()
    width = 0.8 / max(len(conditions), 1)
    for k, cond in enumerate(conditions):
        rates = []
        for arm in arms:
            group = [r for r in rows if r["arm"] == arm and _condition(r) == cond]
            rates.append(100 * np.mean([int(r["success"]) for r in group]) if group else np.nan)
        ax.bar(np.arange(len(arms)) + (k - (len(conditions) - 1) / 2) * width, rates, width, label=cond)
    ax.set_xticks(np.arange(len(arms)), arms)
    ax.set_ylabel("success [%]")
    ax.set_ylim(0, 105)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_title("success per arm")
    fig.tight_layout()
    return _save(fig, path)


def plot_distribution(rows: list[dict], key: str, label: str, limit: float, path, scale: float = 1.0) -> Path:
    """Per arm and condition, each run's ``key`` (x ``scale``) as a dot on a log axis, the ``limit`` as a line."""
    arms, conditions = _groups(rows)
    fig = Figure(figsize=(max(6.0, 1.2 * len(arms) * max(1, len(conditions)) / 2), 3.8))
    ax = fig.add_subplot()
    width = 0.8 / max(len(conditions), 1)
    rng = np.random.default_rng(0)  # the dots' horizontal jitter only
    for k, cond in enumerate(conditions):
        xs, ys = [], []
        for i, arm in enumerate(arms):
            values = [scale * _number(r[key]) for r in rows if r["arm"] == arm and _condition(r) == cond]
            values = [v for v in values if math.isfinite(v) and v > 0]
            xs += list(i + (k - (len(conditions) - 1) / 2) * width + rng.uniform(-0.3, 0.3, len(values)) * width)
            ys += values
        ax.scatter(xs, ys, s=10, label=cond)
    ax.axhline(scale * limit, color="k", lw=0.8, ls="--")
    ax.set_yscale("log")
    ax.set_xticks(np.arange(len(arms)), arms)
    ax.set_ylabel(label)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.tight_layout()
    return _save(fig, path)


def write_bench_page(folder, rows: list[dict], tolerance: float = 0.01, chatter: float = 0.05) -> Path:
    """The figures and report.html of a bench folder (its summary.md and failures.txt already written)."""
    folder = Path(folder)
    figures = []
    if rows:
        plot_success(rows, folder / BENCH_SUCCESS_FIGURE)
        plot_distribution(rows, "steady_rms", "worst steady RMS error [rad]", tolerance, folder / BENCH_RMS_FIGURE)
        plot_distribution(rows, "chatter", "worst whole-run chatter share [%]", chatter,
                          folder / BENCH_CHATTER_FIGURE, scale=100.0)
        plot_distribution(rows, "rate_ratio", "worst 99th-percentile torque rate / its limit", 1.0,
                          folder / BENCH_RATE_FIGURE)
        figures = [BENCH_SUCCESS_FIGURE, BENCH_RMS_FIGURE, BENCH_CHATTER_FIGURE, BENCH_RATE_FIGURE]
    summary = (folder / BENCH_SUMMARY_MD).read_text() if (folder / BENCH_SUMMARY_MD).is_file() else ""
    failures = (folder / BENCH_FAILURES).read_text() if (folder / BENCH_FAILURES).is_file() else ""
    links = " ".join(f"<a href=\"{f}\">{f}</a>" for f in (BENCH_CSV, BENCH_SUMMARY_CSV, BENCH_FAILURES, BENCH_SPEC))
    parts = [f"<p>The files: {links}.</p>", "<h2>Summary</h2>", f"<pre>{html.escape(summary)}</pre>",
             *[f"<img src=\"{f}\" alt=\"{f}\">" for f in figures],
             "<h2>Failures, each with its replay</h2>", f"<pre>{html.escape(failures)}</pre>"]
    return write_page(folder / REPORT_FILE, page(f"afofc bench: {folder.name}", "\n".join(parts)))
