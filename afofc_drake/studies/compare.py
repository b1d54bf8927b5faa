"""Side by side: the fuzzy controller against computed torque, PD and Slotine-Li, under one set of
conditions, on the sweep engine. Every controller runs the same plant, reference, sensing, logs
and metrics: a controller and a condition are each a list of scenario overrides on one base.
"""

import csv
import dataclasses
import io
import itertools
from pathlib import Path

import numpy as np

from afofc_drake.pages.plots import plot_compare_chart, plot_nominal_errors
from afofc_drake.pages.report import csv_page
from afofc_drake.results.atomic import AtomicFolder
from afofc_drake.results.files import COMPARE_CHART, COMPARE_CSV, COMPARE_TABLE, COMPARE_TRACES, REPORT_FILE
from afofc_drake.scenario import Scenario, apply_overrides, load_scenario, validate_scenario
from afofc_drake.studies.engine import Case, engine, joint_values, run_cases

BASE = "tuned-output-feedback"
MISMATCH = 1.3  # the computed-torque and Slotine-Li models' masses: +30 %

# controller -> overrides on the base (the tuned preset: KP, KD, observer eps and the fuzzy gains)
CONTROLLERS = {
    "fuzzy-state-feedback": ["feedback=state"],
    "fuzzy-output-feedback": ["feedback=output"],
    "computed-torque": ["controller=computed-torque", "feedback=state"],
    "computed-torque-mass+30%": ["controller=computed-torque", "feedback=state",
                                 f"computed_torque.model_mass_scale={MISMATCH}"],
    "pd": ["controller=pd", "feedback=state"],
    "pd-output-feedback": ["controller=pd", "feedback=output"],
    "slotine-li": ["controller=slotine-li", "feedback=state", f"slotine_li.model_mass_scale={MISMATCH}"],
}

# condition -> overrides on the base; no controller's model changes with the plant
CONDITIONS = {
    "nominal": [],
    "disturbance 10 N m, 0.5 Hz": ["disturbance.kind=sinusoid", "disturbance.amplitude=[10, 10]",
                                   f"disturbance.frequency={np.pi!r}"],
    "masses +30%": ["plant.m1=5.2", "plant.m2=5.2"],
    "masses -30%": ["plant.m1=2.8", "plant.m2=2.8"],
    "encoder 4096 counts/rev": ["encoder.counts_per_rev=4096"],
    "noise 1e-3 rad": ["encoder.noise_std=0.001", "encoder.seed=1"],
    "actuator limit 150 N m": ["actuation.limit=listed", "actuation.values=[150, 150]"],
}


@dataclasses.dataclass
class CompareRow:
    controller: str
    condition: str
    metrics: dict  # the run's metrics (status, message, steady_rms_error, ...)


def compare_cases(base: Scenario, controllers=None, conditions=None) -> list[Case]:
    """One case per (controller, condition), validated before any run."""
    cases = []
    for controller, condition in itertools.product(controllers or CONTROLLERS, conditions or CONDITIONS):
        scenario = validate_scenario(apply_overrides(base, CONTROLLERS[controller] + CONDITIONS[condition]))
        cases.append(Case(f"{controller} | {condition}", {"controller": controller, "condition": condition}, scenario))
    return cases


def run_compare(base: Scenario | None = None, controllers=None, conditions=None, workers=None, scheduler=None,
                client=None, progress=None) -> tuple[list[CompareRow], dict]:
    """Run every case; returns the rows and the nominal runs' results (for the traces figure)."""
    base = base or load_scenario(BASE)
    cases = compare_cases(base, controllers, conditions)
    rows, nominal = [], {}

    def on_done(case, outcome):
        rows.append(CompareRow(case.values["controller"], case.values["condition"], outcome["metrics"]))
        if outcome["result"] is not None:
            nominal[case.values["controller"]] = outcome["result"]
        if progress is not None:
            progress(len(rows), len(cases), case.run, outcome["metrics"].get("status", "failed"))

    with engine(client, workers, scheduler) as running:
        nominal_cases = [c for c in cases if c.values["condition"] == "nominal"]
        run_cases(nominal_cases, on_done, running, keep_result=True)
        run_cases([c for c in cases if c.values["condition"] != "nominal"], on_done, running)
    order = {(a, b): i for i, (a, b) in enumerate(itertools.product(CONTROLLERS, CONDITIONS))}
    rows.sort(key=lambda r: order[(r.controller, r.condition)])
    return rows, nominal


def compare_csv(rows: list[CompareRow], n: int = 2) -> str:
    keys = (("steady_rms", "steady_rms_error"), ("steady_max", "steady_max_error"), ("peak_torque", "peak_torque"),
            ("peak_applied_torque", "peak_applied_torque"), ("torque_tv_per_s", "torque_tv_per_s"))
    head = ["controller", "condition", "status"] + [f"{name}_q{j + 1}" for name, _ in keys for j in range(n)] + \
        ["wall_time_s", "message"]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(head)
    for r in rows:
        cells = [r.controller, r.condition, r.metrics.get("status", "failed")]
        cells += [f"{v:.6g}" for _, key in keys for v in joint_values(r.metrics, key, n)]
        cells += [f"{r.metrics.get('wall_time_s', float('nan')):.3g}", r.metrics.get("message", "")]
        writer.writerow(cells)
    return buffer.getvalue()


def _worst(metrics: dict) -> float:
    values = joint_values(metrics, "steady_rms_error", 2)
    return max(values) if metrics.get("status") == "ok" and all(np.isfinite(values)) else float("inf")


def compare_table(rows: list[CompareRow]) -> str:
    """Markdown: worst-joint steady RMS error [rad] per controller and condition, the best per condition bold."""
    controllers = list(dict.fromkeys(r.controller for r in rows))
    conditions = list(dict.fromkeys(r.condition for r in rows))
    cell = {(r.controller, r.condition): r.metrics for r in rows}
    best = {c: min(controllers, key=lambda k: _worst(cell[(k, c)])) for c in conditions}
    lines = [("Steady RMS tracking error [rad], worse of the two joints (t >= steady_start); in brackets the "
             "peak |tau| the plant receives [N m]; **best** per condition."), "",
             "| controller | " + " | ".join(conditions) + " |", "|---" * (len(conditions) + 1) + "|"]
    for k in controllers:
        cells = []
        for c in conditions:
            m = cell[(k, c)]
            if m.get("status") != "ok":
                cells.append(m.get("status", "failed"))
                continue
            text = f"{_worst(m):.2g} ({max(joint_values(m, 'peak_applied_torque', 2)):.0f})"
            cells.append(f"**{text}**" if best[c] == k else text)
        lines.append(f"| {k} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def save_compare(rows: list[CompareRow], nominal: dict, folder) -> Path:
    with AtomicFolder(folder) as tmp:
        (tmp / COMPARE_CSV).write_text(compare_csv(rows))
        (tmp / COMPARE_TABLE).write_text(compare_table(rows))
        plot_compare_chart(rows, tmp / COMPARE_CHART)
        plot_nominal_errors(nominal, tmp / COMPARE_TRACES)
        (tmp / REPORT_FILE).write_text(csv_page(
            "afofc compare: controllers side by side",
            f"Every controller on the same plant, reference, sensing and metrics, under every condition. "
            f"Data: <a href=\"{COMPARE_CSV}\">{COMPARE_CSV}</a>, table: <a href=\"{COMPARE_TABLE}\">{COMPARE_TABLE}</a>.",
            compare_csv(rows), [COMPARE_CHART, COMPARE_TRACES]))
    return Path(folder)
