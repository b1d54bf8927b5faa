"""Side by side: the fuzzy controller against computed torque, PD and Slotine-Li, under one set of
conditions, on the sweep engine. Every controller runs the same plant, reference, sensing, logs
and metrics: a controller and a condition are each a list of scenario overrides on one base.
"""

import csv
import dataclasses
import io
import itertools
import math
import re
from pathlib import Path

import numpy as np

from afofc_drake.models.plant_config import make_loop_plant, plant_effort_limits, two_link_arm_of
from afofc_drake.models.robots import mass_matrix_at
from afofc_drake.pages.plots import plot_compare_chart, plot_nominal_errors, plot_payload_errors
from afofc_drake.pages.report import csv_page
from afofc_drake.results.atomic import AtomicFolder
from afofc_drake.results.files import (
    COMPARE_CHART,
    COMPARE_CSV,
    COMPARE_PAYLOAD,
    COMPARE_TABLE,
    COMPARE_TRACES,
    REPORT_FILE,
)
from afofc_drake.scenario import Scenario, apply_overrides, load_scenario, validate_scenario
from afofc_drake.studies.engine import Case, Progress, engine, joint_values, load_spec, run_cases
from afofc_drake.validation import InputError

SPEC_DIR = Path(__file__).parent / "specs"
TWO_LINK_SPEC, ANY_ARM_SPEC = SPEC_DIR / "two-link.yaml", SPEC_DIR / "any-arm.yaml"
BASE = "tuned-output-feedback"
NOT_APPLICABLE = "n/a"  # a row's status where the controller or the condition cannot apply to the arm
SIZED = re.compile(r"^([\w.]+)=(effort|inertia)\*([-+0-9.eE]+)$")  # field=effort*F, field=inertia*F


@dataclasses.dataclass
class CompareSpec:
    """Controllers x conditions, each a list of ``--set`` overrides on the base (YAML; see ``specs/``)."""

    base: str = BASE  # a preset or a scenario YAML
    set: list[str] = dataclasses.field(default_factory=list)  # overrides for every run
    controllers: dict[str, list[str]] = dataclasses.field(default_factory=dict)
    conditions: dict[str, list[str]] = dataclasses.field(default_factory=dict)


def load_compare_spec(path=None, text: str | None = None) -> CompareSpec:
    """A compare spec file (or its ``text``): controllers x conditions, each a list of overrides."""
    spec = load_spec(CompareSpec, "compare spec", path, text)
    where = str(path) if text is None else "compare spec"
    if not spec.controllers or not spec.conditions:
        raise InputError(f"{where}: name at least one controller and one condition")
    if "nominal" not in spec.conditions:
        raise InputError(f"{where}: conditions must include nominal (the traces figure and the reading use it)")
    return spec


def default_spec(base: Scenario) -> Path:
    """The two-link spec for the paper's arms, the any-arm spec otherwise."""
    return TWO_LINK_SPEC if two_link_arm_of(base.plant) is not None else ANY_ARM_SPEC


def sized_overrides(base: Scenario, overrides: list[str]) -> list[str]:
    """``field=effort*F`` and ``field=inertia*F`` written out per joint for the base's arm; others unchanged.

    InputError when the arm declares no effort limit on some joint."""
    out, robot = [], None
    for item in overrides:
        match = SIZED.match(item.replace(" ", ""))
        if match is None:
            out.append(item)
            continue
        field, source, factor = match.group(1), match.group(2), float(match.group(3))
        if source == "effort":
            values = plant_effort_limits(base.plant)
            if not np.all(np.isfinite(values)):
                raise InputError(f"{item}: the arm declares no effort limit on some joint")
        else:
            robot = robot or make_loop_plant(base.plant)
            values = np.diag(mass_matrix_at(robot, base.home))
        out.append(f"{field}={[float(v) for v in factor * values]!r}")
    return out


@dataclasses.dataclass
class CompareRow:
    controller: str
    condition: str
    metrics: dict  # the run's metrics (status, message, steady_rms_error, ...)


@dataclasses.dataclass
class CompareTraces:
    """The runs that come back whole, for the figures: controller -> RunResult."""

    nominal: dict = dataclasses.field(default_factory=dict)
    payload: dict = dataclasses.field(default_factory=dict)  # the payload condition's runs, if the spec has one


def compare_cases(base: Scenario, spec: CompareSpec) -> tuple[list[Case], list["CompareRow"]]:
    """One case per (controller, condition), each checked before any run; a pair that cannot apply to the
    arm (an unknown field for it, a two-link-only override, no effort limit) is a row with its reason."""
    cases, rows = [], []
    for controller, condition in itertools.product(spec.controllers, spec.conditions):
        values = {"controller": controller, "condition": condition}
        try:
            overrides = sized_overrides(base, spec.controllers[controller] + spec.conditions[condition])
            scenario = validate_scenario(apply_overrides(base, overrides))
        except InputError as err:
            rows.append(CompareRow(controller, condition, {"status": NOT_APPLICABLE, "message": str(err)}))
            continue
        cases.append(Case(f"{controller} | {condition}", values, scenario))
    return cases, rows


def run_compare(base: Scenario | None = None, spec: CompareSpec | None = None, workers=None, scheduler=None,
                client=None, progress: Progress | None = None,
                run_timeout: float | None = None) -> tuple[list[CompareRow], CompareTraces]:
    """Run every case of ``spec`` (default: ``default_spec(base)``) on ``base`` (default: the spec's base, with
    its ``set``); returns the rows and the runs the figures need whole. A run past ``run_timeout`` [s] of wall
    time is a row with status timeout."""
    if spec is None:
        spec = load_compare_spec(default_spec(base or load_scenario(BASE)))
    base = base if base is not None else load_scenario(spec.base)
    base = apply_overrides(base, spec.set)
    cases, rows = compare_cases(base, spec)
    traces = CompareTraces()
    if progress:
        progress.start(len(cases))

    def on_done(case, outcome):
        rows.append(CompareRow(case.values["controller"], case.values["condition"], outcome["metrics"]))
        if outcome["result"] is not None:
            kept = traces.nominal if case.values["condition"] == "nominal" else traces.payload
            kept[case.values["controller"]] = outcome["result"]
        if progress:
            progress.update(case.run, outcome["metrics"].get("status", "failed"))

    with engine(client, workers, scheduler) as running:
        # The nominal and payload runs come back whole: the traces figures need their logs.
        traced = [c for c in cases if c.values["condition"] == "nominal" or c.scenario.payload.mass > 0]
        run_cases(traced, on_done, running, run_timeout, keep_result=True)
        run_cases([c for c in cases if c not in traced], on_done, running, run_timeout)
    order = {(a, b): i for i, (a, b) in enumerate(itertools.product(spec.controllers, spec.conditions))}
    rows.sort(key=lambda r: order[(r.controller, r.condition)])
    return rows, traces


def _num_joints(rows: list[CompareRow]) -> int:
    return max((len(r.metrics.get("steady_rms_error", [])) for r in rows), default=0) or 1


def compare_csv(rows: list[CompareRow]) -> str:
    n = _num_joints(rows)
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
    values = list(metrics.get("steady_rms_error", [float("nan")]))
    return max(values) if metrics.get("status") == "ok" and all(np.isfinite(values)) else float("inf")


def compare_table(rows: list[CompareRow]) -> str:
    """Markdown: worst-joint steady RMS error [rad] per controller and condition, the best per condition bold."""
    controllers = list(dict.fromkeys(r.controller for r in rows))
    conditions = list(dict.fromkeys(r.condition for r in rows))
    cell = {(r.controller, r.condition): r.metrics for r in rows}
    best = {c: min(controllers, key=lambda k: _worst(cell[(k, c)])) for c in conditions}
    best = {c: k for c, k in best.items() if math.isfinite(_worst(cell[(k, c)]))}
    lines = [("Steady RMS tracking error [rad], worst joint (t >= steady_start); in brackets the peak |tau| the "
             f"plant receives [N m]; **best** per condition; {NOT_APPLICABLE}: cannot apply to this arm (see "
             f"{COMPARE_CSV})."), "",
             "| controller | " + " | ".join(conditions) + " |", "|---" * (len(conditions) + 1) + "|"]
    for k in controllers:
        cells = []
        for c in conditions:
            m = cell[(k, c)]
            if m.get("status") != "ok":
                cells.append(m.get("status", "failed"))
                continue
            text = f"{_worst(m):.2g} ({max(m['peak_applied_torque']):.3g})"
            cells.append(f"**{text}**" if best.get(c) == k else text)
        lines.append(f"| {k} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def save_compare(rows: list[CompareRow], traces: CompareTraces, folder) -> Path:
    figures = [COMPARE_CHART, COMPARE_TRACES]
    with AtomicFolder(folder) as tmp:
        (tmp / COMPARE_CSV).write_text(compare_csv(rows))
        (tmp / COMPARE_TABLE).write_text(compare_table(rows))
        plot_compare_chart(rows, tmp / COMPARE_CHART)
        plot_nominal_errors(traces.nominal, tmp / COMPARE_TRACES)
        if traces.payload:
            at_time = next(iter(traces.payload.values())).scenario.payload.at_time
            plot_payload_errors(traces.payload, at_time, tmp / COMPARE_PAYLOAD)
            figures.append(COMPARE_PAYLOAD)
        (tmp / REPORT_FILE).write_text(csv_page(
            "afofc compare: controllers side by side",
            f"Every controller on the same plant, reference, sensing and metrics, under every condition. "
            f"Data: <a href=\"{COMPARE_CSV}\">{COMPARE_CSV}</a>, table: <a href=\"{COMPARE_TABLE}\">{COMPARE_TABLE}</a>.",
            compare_csv(rows), figures))
    return Path(folder)
