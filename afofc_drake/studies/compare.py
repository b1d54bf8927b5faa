"""Side by side: the fuzzy controller against computed torque, PD and Slotine-Li, under one set of
conditions, on the study engine. Every controller runs the same plant, reference, sensing, logs and metrics:
a controller and a condition are each a list of scenario overrides on one base.

spec -> cases (one a controller and condition) -> rows (compare.csv, appended as runs finish, so a killed
comparison resumes without running a finished pair again; a folder of another spec is refused) -> page
(compare.md, the figures, report.html). Each run has a wall budget, derived from its controller's nominal run
unless given (``engine.wall_budget``), so that the comparison always ends, and a controller that is slow
everywhere is not cut short for it; a run stopped at its budget reads "over budget" in the table, not a failure.
"""

import dataclasses
import itertools
import math
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed

from afofc_drake.diagrams.references import reference_envelope
from afofc_drake.models.plant_config import two_link_arm_of
from afofc_drake.pages.plots import plot_compare_chart, plot_nominal_errors, plot_payload_errors
from afofc_drake.pages.report import csv_page
from afofc_drake.results import load_result, save_result
from afofc_drake.results.atomic import write_text_atomic
from afofc_drake.results.files import (
    COMPARE_CHART,
    COMPARE_CSV,
    COMPARE_PAYLOAD,
    COMPARE_SPEC,
    COMPARE_TABLE,
    COMPARE_TRACES,
    REPORT_FILE,
    RUNS_DIR,
)
from afofc_drake.scenario import Scenario, apply_overrides, check_scenario, dump_scenario, load_scenario
from afofc_drake.simulation import Metrics, Outcome, RunStatus
from afofc_drake.simulation.outcome import Smoothness, ThetaRange
from afofc_drake.studies.conditions import check_conditions, check_override, sized_overrides
from afofc_drake.studies.engine import Case, engine, outcome_of, run_cases, submit, wall_budget
from afofc_drake.studies.folder import claim_folder, content_hash
from afofc_drake.studies.progress import Progress
from afofc_drake.studies.rows import Column, RowFile, float_repr, per_joint, same, table_text
from afofc_drake.studies.spec import load_spec
from afofc_drake.studies.status import StudyStatus, row_status
from afofc_drake.validation import InputError

SPEC_DIR = Path(__file__).parent / "specs"
TWO_LINK_SPEC, ANY_ARM_SPEC = SPEC_DIR / "two-link.yaml", SPEC_DIR / "any-arm.yaml"
BASE = "tuned-output-feedback"
NOT_APPLICABLE = StudyStatus.NOT_APPLICABLE  # a row's status where the controller or the condition cannot apply
OVER_BUDGET = "over budget"  # the table's word for a run stopped at its wall budget (status timeout): no failure
TRACKS = 0.5  # [-] a cell tracks when its worst steady RMS error is below this x the smallest amplitude


@dataclasses.dataclass
class CompareSpec:
    """Controllers x conditions, each a list of ``--set`` overrides on the base (YAML; see ``specs/``)."""

    base: str = BASE  # a preset or a scenario YAML
    set: list[str] = dataclasses.field(default_factory=list)  # overrides for every run
    controllers: dict[str, list[str]] = dataclasses.field(default_factory=dict)
    conditions: dict[str, list[str]] = dataclasses.field(default_factory=dict)
    wall_budget_factor: float = 8.0  # [-] a run's wall budget = this x its controller's nominal run's wall time
    min_wall_budget: float = 20.0  # [s] ... and at least this


def load_compare_spec(path=None, text: str | None = None) -> CompareSpec:
    """A compare spec file (or its ``text``): controllers x conditions, each a list of overrides."""
    spec = load_spec(CompareSpec, "compare spec", path, text)
    where = str(path) if text is None else "compare spec"
    if not spec.controllers or not spec.conditions:
        raise InputError(f"{where}: name at least one controller and one condition")
    if "nominal" not in spec.conditions:
        raise InputError(f"{where}: conditions must include nominal (the traces figure and the reading use it)")
    if not (spec.wall_budget_factor > 0 and spec.min_wall_budget > 0):
        raise InputError(f"{where}: wall_budget_factor and min_wall_budget must be > 0")
    for item in spec.set:
        check_override(item, f"{where}: set")
    check_conditions(spec.controllers, f"{where}: controllers")
    check_conditions(spec.conditions, f"{where}: conditions")
    return spec


def default_spec(base: Scenario) -> Path:
    """The two-link spec for the paper's arms, the any-arm spec otherwise."""
    return TWO_LINK_SPEC if two_link_arm_of(base.plant) is not None else ANY_ARM_SPEC


@dataclasses.dataclass
class CompareRow:
    controller: str
    condition: str
    outcome: Outcome  # the run's (as its compare.csv row holds it: status, message, the table's figures)


@dataclasses.dataclass
class CompareTraces:
    """The runs that come back whole, for the figures: controller -> Outcome."""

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
            scenario = check_scenario(apply_overrides(base, overrides))
        except InputError as err:
            rows.append(CompareRow(controller, condition, Outcome(None, NOT_APPLICABLE, str(err))))
            continue
        cases.append(Case(f"{controller} | {condition}", values, scenario))
    return cases, rows


KEYS = (("steady_rms", "steady_rms_error"), ("steady_max", "steady_max_error"), ("peak_torque", "peak_torque"),
        ("peak_applied_torque", "peak_applied_torque"), ("torque_tv_per_s", "torque_tv_per_s"),
        ("chatter", "chatter_share"), ("torque_rate", "max_torque_rate"))  # the torque's smoothness, steady window


SCALARS = ("theta_min", "theta_max")  # [N m] the fuzzy controller's parameters (NaN for the others)


def csv_columns(num_joints: int) -> list[Column]:
    """compare.csv's table: the pair, the status, the per-joint figures (``KEYS``), the fuzzy law's theta range,
    the wall time and the message."""
    six = "{:.6g}".format
    return [*same("run", "controller", "condition", "status"),
            *[column for name, key in KEYS for column in per_joint(name, key, num_joints, six)],
            *[Column(key, key, float_repr) for key in SCALARS], Column("wall_time_s", "wall_time_s", "{:.3g}".format),
            *same("message")]


def row_values(run: str, controller: str, condition: str, outcome: Outcome, num_joints: int) -> dict:
    """A pair's flat row: its names, then its outcome's (``Outcome.row``)."""
    return {"run": run, "controller": controller, "condition": condition, **outcome.row(num_joints)}


def row_outcome(row: dict, num_joints: int) -> Outcome:
    """The outcome a row of compare.csv holds (what the table and the chart read); a column a row of an older file
    lacks is no figure."""
    def joints(name):
        return [float(row.get(f"{name}_q{j + 1}") or "nan") for j in range(num_joints)]

    figures = {key: joints(name) for name, key in KEYS}
    smoothness = Smoothness(figures.pop("chatter_share"), figures.pop("max_torque_rate"),
                            figures.pop("torque_tv_per_s"), math.nan, math.nan)
    theta = [float(row.get(key) or "nan") for key in SCALARS]
    metrics = Metrics(**figures, smoothness=smoothness,
                      theta=ThetaRange(*theta, math.nan) if all(math.isfinite(v) for v in theta) else None)
    return Outcome(None, row_status(row["status"]), row.get("message", ""), metrics,
                   wall_time_s=float(row["wall_time_s"]))


def _traced(case: Case) -> bool:
    """The nominal and payload runs come back whole: the traces figures need their logs."""
    return case.values["condition"] == "nominal" or case.scenario.payload.mass > 0


def _reach(s: Scenario) -> float:
    """[rad] the least joint's half range of the reference (the square wave's amplitude)."""
    envelope = reference_envelope(s.reference, s.plant)
    return float(np.min((envelope.q_max - envelope.q_min) / 2))


def run_compare(base: Scenario | None = None, spec: CompareSpec | None = None, folder=None, workers=None,
                scheduler=None, client=None, progress: Progress | None = None,
                run_timeout: float | None = None) -> tuple[list["CompareRow"], CompareTraces]:
    """Run every case of ``spec`` (default: ``default_spec(base)``) on ``base`` (default: the spec's base, with its
    ``set``) not yet in ``folder``'s compare.csv, appending each row as it finishes; then write the page. A run
    past its wall budget (``run_timeout`` [s], else its controller's, ``_budgets``) is a row with status timeout.
    Returns every row and the traced runs."""
    if spec is None:
        spec = load_compare_spec(default_spec(base or load_scenario(BASE)))
    base = base if base is not None else load_scenario(spec.base)
    base = apply_overrides(base, spec.set)
    cases, not_applicable = compare_cases(base, spec)
    folder = Path(folder)
    n = base.num_joints
    order = list(itertools.product(spec.controllers, spec.conditions))
    slug = {f"{a} | {b}": f"{i:03d}" for i, (a, b) in enumerate(order)}
    digest = content_hash([dump_scenario(base)] + [part for case in cases for part in (case.run, dump_scenario(
        case.scenario))] + [f"{r.controller} | {r.condition}: {r.outcome.message}" for r in not_applicable])
    claim_folder(folder, COMPARE_SPEC, digest, yaml_dump_typed(spec), "comparison")
    rows = RowFile(folder / COMPARE_CSV, csv_columns(n))
    for r in not_applicable:
        if f"{r.controller} | {r.condition}" not in rows.done:
            rows.append(row_values(f"{r.controller} | {r.condition}", r.controller, r.condition, r.outcome, n))
    todo = [case for case in cases if case.run not in rows.done]
    if progress:
        progress.start(len(cases), len(cases) - len(todo))

    def on_done(case: Case, outcome: Outcome) -> None:
        if outcome.arrays:
            save_result(outcome, folder / RUNS_DIR / slug[case.run])
        rows.append(row_values(case.run, case.values["controller"], case.values["condition"], outcome, n))
        if progress:
            progress.update(case.run, outcome.status)

    with engine(client, workers, scheduler, needed=bool(todo)) as running:
        budgets = {controller: run_timeout for controller in spec.controllers}
        if todo and run_timeout is None:
            budgets = _budgets(spec, base, todo, rows, running, on_done)
            if progress:
                progress.say("run wall budgets (" + f"{spec.wall_budget_factor:g} x each controller's nominal run): "
                             + ", ".join(f"{k} {v:.3g} s" for k, v in budgets.items()))
            todo = [case for case in todo if case.run not in rows.done]

        def budget_of(case):
            return budgets[case.values["controller"]]

        run_cases([c for c in todo if _traced(c)], on_done, running, budget_of, keep_result=True)
        run_cases([c for c in todo if not _traced(c)], on_done, running, budget_of)
    by_pair = {(r["controller"], r["condition"]): r for r in rows.rows}
    all_rows = [CompareRow(a, b, row_outcome(by_pair[(a, b)], n)) for a, b in order]
    traces = CompareTraces()
    for case in cases:
        if _traced(case) and (folder / RUNS_DIR / slug[case.run]).is_dir():
            kept = traces.nominal if case.values["condition"] == "nominal" else traces.payload
            kept[case.values["controller"]] = load_result(folder / RUNS_DIR / slug[case.run])
    save_compare(all_rows, traces, folder, track_limit=TRACKS * _reach(base),
                 chatter_limit=base.smoothness.warn_share, cutoff=base.smoothness.cutoff)
    return all_rows, traces


def _budgets(spec: CompareSpec, base: Scenario, todo: list[Case], rows: RowFile, client, on_done) -> dict[str, float]:
    """controller -> its runs' wall budget, from the wall time of its own nominal run (``wall_budget``): a
    controller slow under every condition is not cut short for it. The nominal runs come first (rows, unless done),
    the case that is the base itself (when the spec has one) with no budget, the other nominals with the budget of
    the base's wall time; a controller whose nominal did not finish gets that budget too."""
    text = dump_scenario(base)
    same = next((case for case in todo if dump_scenario(case.scenario) == text), None)
    if same is not None:
        outcome = outcome_of(submit(client, same.scenario, None, _traced(same)))
        on_done(same, outcome)
        wall = outcome.task_wall_s
    else:
        done = [r for r in rows.rows if r["status"] == RunStatus.OK and r["condition"] == "nominal"]
        wall = outcome_of(submit(client, base)).task_wall_s if not done else min(float(r["wall_time_s"]) for r in done)
    base_budget = wall_budget(wall, spec.wall_budget_factor, spec.min_wall_budget)
    nominals = [case for case in todo if case.values["condition"] == "nominal" and case.run not in rows.done]
    run_cases(nominals, on_done, client, base_budget, keep_result=True)
    walls = {r["controller"]: float(r["wall_time_s"]) for r in rows.rows
             if r["condition"] == "nominal" and r["status"] == RunStatus.OK}
    return {k: wall_budget(walls[k], spec.wall_budget_factor, spec.min_wall_budget) if k in walls else base_budget
            for k in spec.controllers}


def compare_csv(rows: list["CompareRow"]) -> str:
    """Every row as CSV text, in the spec's order (compare.csv holds them in the order they finished)."""
    n = _num_joints(rows)
    return table_text(csv_columns(n), [row_values(f"{r.controller} | {r.condition}", r.controller, r.condition,
                                                  r.outcome, n) for r in rows])


def _num_joints(rows: list["CompareRow"]) -> int:
    return max((len(r.outcome.metrics.steady_rms_error or []) for r in rows), default=0) or 1


def _worst(outcome: Outcome) -> float:
    values = outcome.metrics.steady_rms_error or [math.nan]
    return max(values) if outcome.ok and all(np.isfinite(values)) else float("inf")


def chatters(metrics: Metrics, chatter_limit: float) -> bool:
    """Whether a cell's worst joint has more than ``chatter_limit`` of its steady torque power above the cut-off
    (a cell without the figure does not)."""
    return metrics.worst("chatter_share") > chatter_limit


def _rate(value: float) -> str:
    return f"{value:.0f}" if value >= 10 else f"{value:.2g}"


def compare_table(rows: list[CompareRow], track_limit: float = math.inf, chatter_limit: float = math.inf,
                  cutoff: float = 20.0) -> str:
    """Markdown: worst-joint steady RMS error [rad] per controller and condition, with what the torque pays for it
    (its peak, its worst joint's chatter share above ``cutoff`` [Hz] and total variation per second). The best per
    condition is bold, among the cells that track (worst error below ``track_limit`` [rad]) and do not chatter
    (worst share at most ``chatter_limit``, else italic): where none does, none is bold."""
    controllers = list(dict.fromkeys(r.controller for r in rows))
    conditions = list(dict.fromkeys(r.condition for r in rows))
    cell = {(r.controller, r.condition): r.outcome for r in rows}

    def rank(k, c):
        m = cell[(k, c)]
        return _worst(m) if not chatters(m.metrics, chatter_limit) else math.inf

    best = {c: min(controllers, key=lambda k: rank(k, c)) for c in conditions}
    best = {c: k for c, k in best.items() if rank(k, c) < track_limit}
    among = ([f"track, below {track_limit:.3g} rad"] if math.isfinite(track_limit) else []) + \
        ([f"do not chatter, at most {100 * chatter_limit:g} % above {cutoff:g} Hz"] if math.isfinite(chatter_limit)
         else [])
    limit = f" (among the cells that {' and '.join(among)})" if among else ""
    lines = [("Steady RMS tracking error [rad], worst joint (t >= steady_start); in brackets what the torque the plant "
              f"receives pays for it: its peak |tau| [N m]; the worst joint's share of its steady power above {cutoff:g} "
              "Hz [%]; the worst joint's steady total variation per second [N m/s]; *italic*: chatters; "
              f"**best** per condition{limit}; {NOT_APPLICABLE}: cannot apply to this arm; {OVER_BUDGET}: stopped at its "
              f"wall budget (status timeout), no failure (see {COMPARE_CSV})."), "",
             "| controller | " + " | ".join(conditions) + " |", "|---" * (len(conditions) + 1) + "|"]
    for k in controllers:
        cells = []
        for c in conditions:
            outcome = cell[(k, c)]
            if not outcome.ok:
                cells.append(OVER_BUDGET if outcome.status == RunStatus.TIMEOUT else str(outcome.status))
                continue
            m = outcome.metrics
            share, tv = m.worst("chatter_share"), m.worst("torque_tv_per_s")
            effort = f"{max(m.peak_applied_torque):.3g}"
            if math.isfinite(share):
                effort += f"; {100 * share:.0f} %; {_rate(tv)}"
            text = f"{_worst(outcome):.2g} ({effort})"
            if best.get(c) == k:
                text = f"**{text}**"
            elif chatters(m, chatter_limit):
                text = f"*{text}*"
            cells.append(text)
        lines.append(f"| {k} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def save_compare(rows: list[CompareRow], traces: CompareTraces, folder, track_limit: float = math.inf,
                 chatter_limit: float = math.inf, cutoff: float = 20.0) -> Path:
    """The comparison's page into ``folder``, file by file (each written whole): compare.csv in the spec's
    order, compare.md (``compare_table``), the chart, the traces figures and report.html."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    figures = [COMPARE_CHART, COMPARE_TRACES]
    text = compare_csv(rows)
    write_text_atomic(folder / COMPARE_CSV, text)
    write_text_atomic(folder / COMPARE_TABLE, compare_table(rows, track_limit, chatter_limit, cutoff))
    plot_compare_chart(rows, folder / COMPARE_CHART)
    plot_nominal_errors(traces.nominal, folder / COMPARE_TRACES)
    if traces.payload:
        at_time = next(iter(traces.payload.values())).scenario.payload.at_time
        plot_payload_errors(traces.payload, at_time, folder / COMPARE_PAYLOAD)
        figures.append(COMPARE_PAYLOAD)
    write_text_atomic(folder / REPORT_FILE, csv_page(
        "afofc compare: controllers side by side",
        f"Every controller on the same plant, reference, sensing and metrics, under every condition. "
        f"Data: <a href=\"{COMPARE_CSV}\">{COMPARE_CSV}</a>, table: <a href=\"{COMPARE_TABLE}\">{COMPARE_TABLE}</a>; "
        f"the spec as run: <a href=\"{COMPARE_SPEC}\">{COMPARE_SPEC}</a>.", text, figures))
    return folder
