"""HTML pages, readable from a file with no server: a run's report.html, a sweep's, and the
reproduction's index.html. Figures and the replay are files beside the page, linked relatively."""

from __future__ import annotations

import dataclasses
import html
import json
from pathlib import Path

from afofc_drake.diagrams.controllers import controller_name
from afofc_drake.results.atomic import write_text_atomic
from afofc_drake.scenario import dump_scenario
from afofc_drake.simulation import Metrics, Outcome
from afofc_drake.simulation.status import RunStatus
from afofc_drake.simulation.timing import timing_to_dict

STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.92em; display: block; max-width: 100%;
        overflow-x: auto; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; }
td.num { text-align: right; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.4em 0; }
iframe { width: 100%; height: 560px; border: 1px solid #bbb; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
.status-ok { color: #176f2c; } .status-failed, .status-timeout { color: #b00020; font-weight: bold; }
.status-warning { color: #9a5b00; font-weight: bold; }
.note { background: #fff8e1; border-left: 4px solid #f0b400; padding: 0.5em 1em; }
"""


def page(title: str, body: str) -> str:
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{html.escape(title)}</title>"
            f"<style>{STYLE}</style></head>\n<body>\n<h1>{html.escape(title)}</h1>\n{body}\n</body></html>\n")


def table(head: list[str], rows: list[list]) -> str:
    def cell(v):
        return f"<td class=\"num\">{v:.4g}</td>" if isinstance(v, float) else f"<td>{html.escape(str(v))}</td>"

    out = ["<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>"]
    out += ["<tr>" + "".join(cell(v) for v in row) + "</tr>" for row in rows]
    return "\n".join(out) + "</table>"


def metrics_table(metrics: Metrics) -> str:
    n = len(metrics.max_error or [])
    rows = []
    for key, unit in (("rms_error", "rad"), ("max_error", "rad"), ("steady_rms_error", "rad"),
                      ("steady_max_error", "rad"), ("peak_torque", "N m"), ("peak_applied_torque", "N m")):
        values = getattr(metrics, key)
        if values is not None:
            rows.append([f"{key} [{unit}]", *[float(v) for v in values]])
    return table(["metric", *[f"joint {j + 1}" for j in range(n)]], rows)


def run_report(result: Outcome, figures: list[str], replay: str | None) -> str:
    """report.html of one run folder (the files named in ``figures`` and ``replay`` sit beside it)."""
    m, s, status = result.metrics, result.scenario, result.status
    parts = [(f"<p>{html.escape(s.description or 'afofc run')}: {html.escape(str(s.plant))}, controller "
             f"<b>{html.escape(controller_name(s.controller))}</b>, {html.escape(s.feedback)} feedback, {s.duration:g} s simulated.</p>"),
             f"<p class=\"status-{html.escape(status)}\">status: {html.escape(status)}"
             + (f": {html.escape(result.message)}" if status != RunStatus.OK else "") + "</p>",
             *[f"<p class=\"status-warning\">warning: {html.escape(w)}</p>" for w in m.warnings],
             "<h2>Metrics</h2>", f"<p>steady = t &ge; {s.steady_start:g} s.</p>", metrics_table(m)]
    if m.joint_torque_bound is not None:
        n = len(m.joint_torque_bound)
        parts += ["<h3>Limits, per joint</h3>", table(["limit", *[f"joint {j + 1}" for j in range(n)]], [
            ["the controller's budget [N m]", *[float(v) for v in m.joint_torque_bound]],
            ["peak |tau| [N m]", *[float(v) for v in m.peak_torque or []]],
            ["steady window at the budget [%]", *[100 * float(v) for v in m.time_at_bound or []]],
            ["the file's effort limit [N m]", *[float(v) for v in m.effort_limits or []]]])]
    if m.smoothness is not None:
        smooth = m.smoothness
        n = len(smooth.chatter_share)
        parts += [("<h3>Smoothness of the torque the plant receives, per joint</h3>"
                   f"<p>Over the steady window, sampled every {1000 * smooth.torque_sample_period:g} ms (the control "
                   "tick of a sampled loop, the log period of a continuous one); the mean removed. A share above "
                   f"{100 * s.smoothness.warn_share:g} % is chatter (a warning above).</p>"),
                  table(["metric", *[f"joint {j + 1}" for j in range(n)]], [
                      [f"power above {smooth.chatter_cutoff:g} Hz [%]", *[100 * float(v) for v in smooth.chatter_share]],
                      ["largest torque rate [N m/s]", *[float(v) for v in smooth.max_torque_rate]],
                      ["total variation per second [N m/s]", *[float(v) for v in smooth.torque_tv_per_s]]])]
    task = m.task_space
    scalars = {"torque_bound": m.torque_bound, **(dataclasses.asdict(m.theta) if m.theta else {}),
               "wall_time_s": result.wall_time_s, "real_time_factor": m.real_time_factor, "t_end": m.t_end,
               **({k: getattr(task, k) for k in ("frame_error_rms", "frame_error_steady_rms", "frame_error_steady_max",
                                                 "ik_residual_max")} if task else {})}
    extra = [(k, v) for k, v in scalars.items() if v is not None]
    parts.append(table(["quantity", "value"], [[k, float(v)] for k, v in extra]))
    if m.integrator is not None:
        parts.append(f"<pre>integrator: {html.escape(json.dumps(m.integrator))}</pre>")
    timing = timing_to_dict(m.timing) if m.timing is not None else m.extra.get("timing")  # an older file's: as read
    if timing is not None:  # afofc arm / afofc control: the loop over LCM
        parts.append(f"<h3>Timing</h3><pre>{html.escape(json.dumps(timing, indent=1))}</pre>")
    parts.append("<h2>Figures</h2>")
    parts += [f"<img src=\"{html.escape(f)}\" alt=\"{html.escape(f)}\">" for f in figures]
    if replay:
        parts += ["<h2>Replay</h2>", (f"<p>The arm at q(t), and a translucent ghost beside it at q_desired(t) "
                  f"(Drake Meshcat; <a href=\"{html.escape(replay)}\">open the replay alone</a>).</p>"),
                  f"<iframe src=\"{html.escape(replay)}\" title=\"replay\"></iframe>"]
    parts += ["<h2>Scenario as run</h2>", f"<pre>{html.escape(dump_scenario(s))}</pre>"]
    return page(f"afofc run: {s.description or controller_name(s.controller)}", "\n".join(parts))


def csv_page(title: str, intro: str, csv_text: str, figures: list[str], links: list[tuple[str, str]] = ()) -> str:
    """A sweep-level page: a CSV file as a table, its figures, and links (label, href)."""
    import csv
    import io

    reader = list(csv.reader(io.StringIO(csv_text)))
    head, rows = (reader[0], reader[1:]) if reader else ([], [])
    parts = [f"<p>{intro}</p>", table(head, rows)]
    parts += [f"<img src=\"{html.escape(f)}\" alt=\"{html.escape(f)}\">" for f in figures]
    if links:
        parts.append("<ul>" + "".join(f"<li><a href=\"{html.escape(h)}\">{html.escape(t)}</a></li>"
                                      for t, h in links) + "</ul>")
    return page(title, "\n".join(parts))


def write_page(path, text: str) -> Path:
    write_text_atomic(path, text)
    return Path(path)
