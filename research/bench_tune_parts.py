"""Where a tune's wall time goes, on one worker: the runs themselves against everything around them (the cluster,
Dask's round trips, Optuna, the files and the page), and where a tick of its loop goes.

Run: .venv/bin/python research/bench_tune_parts.py [SPEC] [--trials N] [--set KEY=VALUE ...] [--repeat R] [--out FILE]
(SPEC default specs/tune/ur10.yaml, the docs' UR10 tune; N default 40; each --set is added to the spec's; R default 3,
for the tick split; FILE default docs/results/peers/tune_parts.md)

The tune runs as ``bench_tune_forms`` runs it (``run_tune``, one worker, a trial budget of 300 s, a temporary folder),
with timers wrapped around the study's calls in this process (the worker is not touched: its runs report their own
wall times in their outcomes):
- the cluster: ``engine.make_client`` (the scheduler, the nanny and its worker process, which imports what this
  script imports) and ``engine.close_client``;
- the runs: each task's ``Outcome.wall_time_s``, ``simulate``'s stepping (``Simulator.AdvanceTo`` in pieces, with the
  monitor's look between them); the rest of each task (``Outcome.task_wall_s`` less that): its diagram build, the
  Simulator's set-up, the metrics;
- Dask: from a task's submit to its future done, less the task's wall time (the scenario's pickling as YAML and back,
  the scheduler's hand-offs), plus the fetch of its result;
- the study between trials: from a result fetched to the next submit (tell, trials.csv, ask, the trial's scenario);
- the page (``write_tune_page``); the rest: the total less all of the above (the folder, the study's set-up, the
  base trial's own bookkeeping).

The tick split is ``bench_tick.breakdown`` on the spec's base scenario (its overrides and ``--set`` applied), in this
process.
"""

import argparse
import dataclasses
import os
import sys
import tempfile
import time
from pathlib import Path

# the benchmarks' shared glue (timing, bench_tick)
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from bench_tick import breakdown
from timing import write_table

from afofc_drake.studies import engine
from afofc_drake.studies.tune import load_tune_spec, run_tune, scheduler, study

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "results" / "peers" / "tune_parts.md"


class _Clock:
    """Seconds spent in each wrapped call, and the task events (submit, done, fetched) in order."""

    def __init__(self):
        self.spent: dict[str, float] = {}
        self.events: list[tuple[str, float]] = []
        self.outcomes: list = []

    def timed(self, name: str, function):
        def call(*args, **kwargs):
            start = time.perf_counter()
            try:
                return function(*args, **kwargs)
            finally:
                self.spent[name] = self.spent.get(name, 0.0) + time.perf_counter() - start
        return call


def _wrap(clock: _Clock) -> list[tuple[object, str, object]]:
    """Put the timers in place; the (module, name, original) to put back."""
    originals = [(module, name, getattr(module, name)) for module, name in (
        (engine, "make_client"), (engine, "close_client"), (study, "write_tune_page"), (scheduler, "submit"),
        (scheduler, "outcome_of"))]
    engine.make_client = clock.timed("cluster start", engine.make_client)
    engine.close_client = clock.timed("cluster close", engine.close_client)
    study.write_tune_page = clock.timed("page", study.write_tune_page)
    submit, outcome_of = scheduler.submit, scheduler.outcome_of

    def timed_submit(*args, **kwargs):
        clock.events.append(("submit", time.perf_counter()))
        return submit(*args, **kwargs)

    def timed_outcome_of(future):
        clock.events.append(("done", time.perf_counter()))
        outcome = outcome_of(future)
        clock.events.append(("fetched", time.perf_counter()))
        clock.outcomes.append(outcome)
        return outcome
    scheduler.submit, scheduler.outcome_of = timed_submit, timed_outcome_of
    return originals


def tune_parts(spec, folder: Path) -> tuple[dict[str, float], int, object]:
    """[s] each part of one tune of ``spec`` on one worker (the module docstring), the trials and the summary."""
    clock = _Clock()
    originals = _wrap(clock)
    try:
        start = time.perf_counter()
        summary = run_tune(spec, folder, workers=1, run_timeout=300.0)
        total = time.perf_counter() - start
    finally:
        for module, name, original in originals:
            setattr(module, name, original)
    times = {kind: [t for k, t in clock.events if k == kind] for kind in ("submit", "done", "fetched")}
    runs = sum(o.wall_time_s for o in clock.outcomes)
    tasks = sum(o.task_wall_s for o in clock.outcomes)
    dask = sum(d - s for s, d in zip(times["submit"], times["done"])) - tasks
    dask += sum(f - d for d, f in zip(times["done"], times["fetched"]))
    between = sum(s - f for f, s in zip(times["fetched"], times["submit"][1:]))
    parts = {"cluster start": clock.spent["cluster start"], "the runs (stepping, monitor)": runs,
             "the rest of each task (build, set-up, metrics)": tasks - runs,
             "Dask (to each task and back)": dask, "the study between trials (tell, csv, ask, scenario)": between,
             "page": clock.spent["page"], "cluster close": clock.spent["cluster close"]}
    parts["the rest"] = total - sum(parts.values())
    parts["total"] = total
    return parts, len(clock.outcomes), summary


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("spec", nargs="?", default=str(ROOT / "specs" / "tune" / "ur10.yaml"))
    parser.add_argument("--trials", type=int, default=40)
    parser.add_argument("--set", action="append", default=[], dest="sets")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--out", default=str(OUT))
    args = parser.parse_args(argv)
    base = load_tune_spec(args.spec)
    spec = dataclasses.replace(base, set=[*base.set, *args.sets], trials=args.trials)
    load_start = os.getloadavg()[0]
    parts, trials, summary = tune_parts(spec, Path(tempfile.mkdtemp(prefix="bench-tune-parts-")) / "tune")
    total = parts["total"]
    table = ["| part of the tune | wall [s] | per trial [ms] | share |", "|---|---|---|---|"]
    for name, seconds in parts.items():
        table.append(f"| {name} | {seconds:.2f} | {1e3 * seconds / trials:.0f} | {100 * seconds / total:.0f} % |")
        print(table[-1], flush=True)
    spec_name = Path(args.spec).resolve()
    spec_name = spec_name.relative_to(ROOT) if spec_name.is_relative_to(ROOT) else spec_name
    sets = "".join(f" `--set {s}`" for s in args.sets)
    table += ["", (f"{trials} trials of `{spec_name}`{sets} on 1 worker, best trial {summary.best_trial} "
                   f"({summary.best_value:.4g} rad).")]
    row = breakdown(spec.base, spec.set, args.repeat)
    columns = [c for c in row if c != "count"]
    table += ["", "| a tick of its loop [us] | " + " | ".join(columns) + " |", "|---|" + "---|" * len(columns),
              f"| {row['count']} ticks | " + " | ".join(f"{row[c]:.1f}" for c in columns) + " |"]
    print(table[-1], flush=True)
    write_table(Path(args.out), table, f"`research/bench_tune_parts.py --trials {args.trials}{sets}`", load_start)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
