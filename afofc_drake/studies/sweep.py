"""Sweeps: many runs of the loop as tasks on ``dask.distributed``; rows appended as runs finish.

A sweep spec (YAML, ``SweepSpec``) is a base scenario, overrides, a cartesian grid over dotted
fields and an optional seeded Monte Carlo draw. ``expand`` turns it into cases, each a validated
scenario with a stable run name. ``run_cases`` submits them to a client (a ``LocalCluster`` of
worker processes bound to localhost, or an existing scheduler) and hands each finished run to a
callback as it completes; ``run_sweep`` appends each one as a row of ``sweep.csv`` at once, so a
sweep killed half way keeps every finished row, and the same command into the same folder runs
only the missing runs (the folder's ``sweep.yaml`` carries the spec hash). A run that fails is a
row with its status and message, never an exception. Knows nothing of what a run computes beyond
its scenario and metrics.
"""

# No `from __future__ import annotations`: pydrake's YAML reader needs real types in SweepSpec.

import dataclasses
import itertools
import time
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump, yaml_dump_typed

from afofc_drake.pages import save_run_with_pages
from afofc_drake.pages.plots import plot_sweep
from afofc_drake.pages.report import csv_page, write_page
from afofc_drake.results.files import REPORT_FILE, RUNS_DIR, SWEEP_CSV, SWEEP_FIGURE, SWEEP_SPEC
from afofc_drake.scenario import apply_overrides, check_scenario, dump_scenario, load_scenario
from afofc_drake.simulation import Outcome, RunStatus
from afofc_drake.studies.engine import Case, engine, run_cases
from afofc_drake.studies.folder import claim_folder, content_hash
from afofc_drake.studies.progress import Progress
from afofc_drake.studies.rows import Column, RowFile, float_repr, per_joint, read_rows, same
from afofc_drake.studies.spec import load_spec
from afofc_drake.validation import InputError


@dataclasses.dataclass
class RandomField:
    """One Monte Carlo field: exactly one of ``uniform: [lo, hi]`` (floats) or ``integers: [lo, hi)``."""

    uniform: list[float] = dataclasses.field(default_factory=list)
    integers: list[int] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class RandomSpec:
    samples: int = 0  # draws; 0 = no Monte Carlo
    seed: int = 0  # numpy default_rng seed: the same spec draws the same values
    fields: dict[str, RandomField] = dataclasses.field(default_factory=dict)


@dataclasses.dataclass
class SweepSpec:
    base: str = "paper-state-feedback"  # a preset name or a scenario YAML path
    set: list[str] = dataclasses.field(default_factory=list)  # overrides for every run, as --set
    # dotted field -> values; each value is kept as YAML text ("3000", "[1, 2]", "state")
    grid: dict[str, list[str]] = dataclasses.field(default_factory=dict)
    random: RandomSpec = dataclasses.field(default_factory=RandomSpec)


def _grid_as_text(raw: dict, where: str, grid: dict) -> dict:
    values = raw.pop("grid", None) or {}
    if not isinstance(values, dict) or not all(isinstance(v, list) and v for v in values.values()):
        raise InputError(f"{where}: grid must map each dotted field to a non-empty list of values")
    grid.update({key: [_as_yaml_text(v) for v in vs] for key, vs in values.items()})
    return raw


def load_sweep_spec(path=None, text: str | None = None) -> SweepSpec:
    """A spec file (or its ``text``). Grid values may be any YAML (numbers, strings, lists): each is kept as YAML
    text."""
    grid: dict[str, list[str]] = {}
    where = "sweep spec" if text is not None else str(path)
    spec = load_spec(SweepSpec, "sweep spec", path, text, prepare=lambda raw: _grid_as_text(raw, where, grid))
    spec.grid = grid
    return spec


def sweep_spec_from_text(text: str) -> SweepSpec:
    return load_sweep_spec(text=text)


def _as_yaml_text(value) -> str:
    if isinstance(value, str):
        return value
    return yaml_dump(value).strip().removesuffix("...").strip()


def dump_sweep_spec(spec: SweepSpec) -> str:
    return yaml_dump_typed(spec)


def _draws(spec: RandomSpec) -> list[dict[str, str]]:
    if spec.samples < 0:
        raise InputError(f"random.samples must be >= 0, got {spec.samples}")
    if spec.samples == 0:
        return [{}]
    if not spec.fields:
        raise InputError("random.fields is empty: name at least one field to draw")
    rng = np.random.default_rng(spec.seed)
    draws = [{} for _ in range(spec.samples)]
    for key, field in spec.fields.items():  # field by field, so adding a field leaves the others' draws alone
        if bool(field.uniform) == bool(field.integers):
            raise InputError(f"random.fields.{key}: give exactly one of uniform: [lo, hi] or integers: [lo, hi]")
        bounds = field.uniform or field.integers
        if len(bounds) != 2 or not bounds[0] < bounds[1]:
            raise InputError(f"random.fields.{key}: bounds must be [lo, hi] with lo < hi, got {bounds}")
        if field.uniform:
            values = [repr(float(v)) for v in rng.uniform(bounds[0], bounds[1], spec.samples)]
        else:
            values = [str(int(v)) for v in rng.integers(bounds[0], bounds[1], spec.samples)]
        for draw, value in zip(draws, values):
            draw[key] = value
    return draws


def expand(spec: SweepSpec) -> list[Case]:
    """Every case of the spec (grid x draws, in a stable order), each scenario validated.

    A bad value raises InputError naming the field and the run it came from, before any run starts.
    """
    base = load_scenario(spec.base, spec.set)
    keys = list(spec.grid)
    combos = list(itertools.product(*(spec.grid[k] for k in keys))) if keys else [()]
    draws = _draws(spec.random)
    cases = []
    for i, (combo, draw) in enumerate(itertools.product(combos, draws)):
        values = dict(zip(keys, combo)) | draw
        run = f"run-{i:04d}"
        try:
            overrides = [f"{k}={v}" for k, v in values.items()]
            # Another arm is loaded as --set loads it, so that the one-entry lists are sized by its joints.
            scenario = check_scenario(load_scenario(spec.base, [*spec.set, *overrides]) if "plant" in values
                                      else apply_overrides(base, overrides))
        except InputError as err:
            described = ", ".join(f"{k}={v}" for k, v in values.items())
            raise InputError(f"{run} ({described}): {err}") from err
        cases.append(Case(run, values, scenario))
    return cases


def spec_hash(cases: list[Case]) -> str:
    """What the runs compute: the expanded scenarios, by run (so an edit of a base preset counts)."""
    return content_hash(part for case in cases for part in (case.run, dump_scenario(case.scenario)))


# ---- rows ---------------------------------------------------------------------------------------

def csv_columns(fields: list[str], num_joints: int) -> list[Column]:
    """sweep.csv's table: the run, its swept fields, its outcome's status and message, the per-joint figures and
    the wall time."""
    per_joint_columns = [column for name, key in (("steady_rms", "steady_rms_error"), ("max_error", "max_error"),
                                                  ("peak_torque", "peak_torque"))
                         for column in per_joint(name, key, num_joints)]
    return [*same("run", *fields, "status", "message"), *per_joint_columns, Column("wall_time_s", "wall_time_s",
                                                                                   float_repr)]


def row_values(case: Case, outcome: Outcome, num_joints: int) -> dict:
    """A case's flat row: its run and swept values, then its outcome's (``Outcome.row``)."""
    return {"run": case.run, **case.values, **outcome.row(num_joints)}


# ---- the sweep ----------------------------------------------------------------------------------

def write_sweep_page(folder: Path) -> Path:
    """report.html of a sweep folder: every row, the summary plot, the spec, links to kept run reports."""
    runs = sorted(p.parent.name for p in (folder / RUNS_DIR).glob(f"*/{REPORT_FILE}"))
    links = [(f"{run}: report", f"{RUNS_DIR}/{run}/{REPORT_FILE}") for run in runs]
    intro = (f"One row per run, in the order the runs finished. The spec as run: <a href=\"{SWEEP_SPEC}\">{SWEEP_SPEC}</a>;"
             f" the rows: <a href=\"{SWEEP_CSV}\">{SWEEP_CSV}</a>.")
    return write_page(folder / REPORT_FILE, csv_page(f"afofc sweep: {folder.name}", intro,
                                                     (folder / SWEEP_CSV).read_text(), [SWEEP_FIGURE], links))


@dataclasses.dataclass
class SweepSummary:
    folder: Path
    total: int
    skipped: int  # already in sweep.csv from an earlier, interrupted or finished, call
    counts: dict[RunStatus, int]  # status -> rows of this call
    wall_s: float


def run_sweep(spec: SweepSpec, folder, workers: int | None = None, scheduler: str | None = None,
              run_timeout: float | None = None, keep_logs: bool = False, client=None,
              progress: Progress | None = None) -> SweepSummary:
    """Run every case of ``spec`` not yet in ``folder/sweep.csv``; append each row as it finishes."""
    cases = expand(spec)  # validates every scenario first
    folder = Path(folder)
    digest = spec_hash(cases)
    claim_folder(folder, SWEEP_SPEC, digest, dump_sweep_spec(spec), "sweep")
    n = max(case.scenario.num_joints for case in cases)
    rows = RowFile(folder / SWEEP_CSV, csv_columns(list(spec.grid) + list(spec.random.fields), n))
    todo = [case for case in cases if case.run not in rows.done]
    if progress:
        progress.start(len(cases), len(cases) - len(todo))
    counts: dict[str, int] = {}
    start = time.perf_counter()

    def on_done(case: Case, outcome: Outcome) -> None:
        if keep_logs and outcome.scenario is not None:
            save_run_with_pages(outcome, folder / RUNS_DIR / case.run)
        rows.append(row_values(case, outcome, n))
        counts[outcome.status] = counts.get(outcome.status, 0) + 1
        if progress:
            progress.update(case.run, outcome.status)

    with engine(client, workers, scheduler, needed=bool(todo)) as running:
        run_cases(todo, on_done, running, run_timeout, keep_result=keep_logs)
    plot_sweep(read_rows(folder / SWEEP_CSV), list(spec.grid) + list(spec.random.fields), n, folder / SWEEP_FIGURE)
    write_sweep_page(folder)
    return SweepSummary(folder, len(cases), len(cases) - len(todo), counts, time.perf_counter() - start)
