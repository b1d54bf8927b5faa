"""A generalisation benchmark (issue 43): arms x controllers x sensor sets x model errors, on seeded draws of cases
per arm (a home posture in a stated share of each joint range, a smooth task that starts at rest there), each run
judged as an arm's driver would judge it, on the study engine.

spec (``bench.spec``: ``BenchSpec``, ``load_bench_spec``) -> cases (``bench.cases``: ``draw_cases`` per arm, then
``bench_cases``: each a list of ``--set`` overrides on its controller's base preset, so that ``afofc run BASE --set
...`` replays it exactly) -> rows (``bench.rows``: the success rule, bench.csv appended as runs finish, a second
call running only what is missing) -> summary (summary.csv, summary.md, failures.txt) and the page (report.html,
``pages.bench_page``); here, the run.

A run is a success (``judge``) when it finished (status ok), its worst joint's steady RMS error is within the
spec's ``tolerance``, and on every joint, over the whole run, start included (``Smoothness.run_chatter_share``,
``run_torque_rate``, ``torque_rate_limit``), its torque power above the cut-off is within ``chatter`` and the 99th
percentile of its torque rate within the joint's limit (``scenario.smoothness``: the arm's effort limit / 87 ms,
or the arm's own ``smoothness.rate_limit``, e.g. the Panda's 1000 N m/s). A row names the first criterion that
failed (``Reason``).

Throughput (issue 46.3): the runs are submitted arm by arm, and a worker keeps what the references build once per
arm in its process (``diagrams.references.reference_caches``: the arm's plant, the paths' IK, the waypoints'
trajectories; numba's kernels are loaded once per process): each row carries the worker's cache counts after its
run, and the summary says the most any worker reused and the runs per minute.
"""


import dataclasses
import time
from pathlib import Path

from pydrake.common.yaml import yaml_dump_typed

from afofc_drake.results.atomic import write_text_atomic
from afofc_drake.results.files import BENCH_CSV, BENCH_FAILURES, BENCH_SPEC, BENCH_SUMMARY_CSV, BENCH_SUMMARY_MD
from afofc_drake.simulation import Outcome
from afofc_drake.studies.bench.cases import BenchCase, Draw, arm_limits_of, bench_cases, draw_cases, pairs, plant_text
from afofc_drake.studies.bench.rows import (
    COLUMNS,
    Judged,
    Reason,
    failures_markdown,
    judge,
    row_values,
    spec_order,
    summary_csv,
    summary_markdown,
    summary_rows,
    throughput,
)
from afofc_drake.studies.bench.spec import BenchArm, BenchController, BenchSpec, CaseDraws, load_bench_spec
from afofc_drake.studies.engine import engine, one_line, prepare_workers, run_task
from afofc_drake.studies.folder import claim_folder, content_hash
from afofc_drake.studies.progress import Progress
from afofc_drake.studies.rows import RowFile, read_rows
from afofc_drake.studies.status import StudyStatus


def bench_task(scenario, run_timeout: float | None) -> tuple[Outcome, dict]:
    """On a worker: one run (``engine.run_task``), and the worker's reference cache counts after it."""
    from afofc_drake.diagrams.references import reference_caches

    cpu = time.process_time()
    outcome = run_task(scenario, run_timeout, False)
    stats = {"cpu_s": time.process_time() - cpu}  # [s] the worker's CPU time: the run's cost on an idle core
    for cache in reference_caches():
        stats.update(cache.stats())
    return outcome, stats


# ---- the bench ----------------------------------------------------------------------------------

@dataclasses.dataclass
class BenchSummary:
    folder: Path
    total: int
    skipped: int  # already in bench.csv
    ran: int
    wall_s: float


def spec_digest(cases: list[BenchCase]) -> str:
    return content_hash(part for c in cases for part in (c.run, c.base, *c.overrides))


def write_results(folder: Path, spec: BenchSpec, wall_s: float | None = None) -> list[dict]:
    """summary.csv, summary.md, failures.txt and report.html from bench.csv; the summary rows."""
    from afofc_drake.pages.bench_page import write_bench_page

    rows = read_rows(folder / BENCH_CSV)
    summary = summary_rows(rows, spec_order(spec))
    speed = throughput(rows, wall_s)
    write_text_atomic(folder / BENCH_SUMMARY_CSV, summary_csv(summary))
    write_text_atomic(folder / BENCH_SUMMARY_MD, summary_markdown(summary, spec, speed))
    write_text_atomic(folder / BENCH_FAILURES, failures_markdown(rows))
    write_bench_page(folder, rows, spec.tolerance, spec.chatter)
    return summary


def run_bench(spec: BenchSpec, folder, workers: int | None = None, scheduler: str | None = None, client=None,
              progress: Progress | None = None, cases: list[BenchCase] | None = None) -> BenchSummary:
    """Run every case of ``spec`` not yet in ``folder/bench.csv``, appending each row as it finishes (a case that
    cannot apply is a row at once), then write the summary and the page."""
    cases = cases if cases is not None else bench_cases(spec)
    folder = Path(folder)
    claim_folder(folder, BENCH_SPEC, spec_digest(cases), yaml_dump_typed(spec), "bench")
    rows = RowFile(folder / BENCH_CSV, COLUMNS)
    todo = [c for c in cases if c.run not in rows.done]
    if progress:
        progress.start(len(cases), len(cases) - len(todo))
    start = time.perf_counter()

    def done(case: BenchCase, outcome: Outcome, caches: dict) -> None:
        judged = judge(outcome, spec.tolerance, spec.chatter)
        rows.append(row_values(case, outcome, judged, caches))
        if progress:
            progress.update(case.run, str(outcome.status), str(judged.reason))

    for case in [c for c in todo if c.scenario is None]:
        done(case, Outcome(None, StudyStatus.NOT_APPLICABLE, case.message), {})
    runnable = [c for c in todo if c.scenario is not None]
    with engine(client, workers, scheduler, needed=bool(runnable)) as running:
        if runnable:
            _run(running, runnable, spec.run_timeout or None, done)
    wall = time.perf_counter() - start
    write_results(folder, spec, wall if runnable else None)
    return BenchSummary(folder, len(cases), len(cases) - len(todo), len(todo), wall)


def _run(client, cases: list[BenchCase], run_timeout: float | None, done) -> None:
    """Submit the cases arm by arm (earlier arms first, so a worker runs one arm's cases in a row and its caches
    answer), hand each finished run to ``done`` as it completes."""
    from distributed import as_completed

    prepare_workers(client, [c.scenario for c in cases])
    futures = [client.submit(bench_task, c.scenario, run_timeout, pure=False, priority=-k)
               for k, c in enumerate(cases)]
    case_of = {f.key: c for f, c in zip(futures, cases)}
    for future in as_completed(futures):
        case = case_of[future.key]
        try:
            outcome, caches = future.result()
        except Exception as err:  # noqa: BLE001 (a lost worker: a failed row)
            outcome, caches = Outcome.failed(one_line(err)), {}
        future.release()
        done(case, outcome, caches)


__all__ = ["COLUMNS", "BenchArm", "BenchCase", "BenchController", "BenchSpec", "BenchSummary", "CaseDraws", "Draw",
           "Judged", "Reason", "arm_limits_of", "bench_cases", "bench_task", "draw_cases", "judge", "load_bench_spec",
           "pairs", "plant_text", "run_bench", "summary_rows", "write_results"]

