"""Speedup of the sweep engine: 16 paper-state-feedback variants on 1 and on 2 local worker processes.

Run: .venv/bin/python benchmarks/bench_sweep.py [--runs N]
Each cluster is started and warmed up (one short task per worker, so pydrake is imported) before
the clock starts; the clock covers submitting every run and collecting every row. Per-task
overhead = (engine wall time x workers - the runs' own wall time) / runs: what the engine adds to
a run (serialisation, scheduling, the result's trip back). Both in one run, so the ratio compares.
"""

import sys
import time

from afofc_drake.studies.engine import engine, run_cases
from afofc_drake.studies.sweep import expand, sweep_spec_from_text


def spec_text(runs: int) -> str:
    gammas = ", ".join(str(1000 + 250 * i) for i in range(runs))
    return f"base: paper-state-feedback\ngrid: {{controller.fuzzy.gamma: [{gammas}]}}\n"


def time_engine(cases, workers: int) -> tuple[float, float]:
    with engine(workers=workers) as client:
        warm = expand(sweep_spec_from_text("base: paper-state-feedback\nset: [duration=0.05, steady_start=0.01]\n"))
        run_cases(warm * workers, lambda c, o: None, client)
        task_walls = []
        start = time.perf_counter()
        run_cases(cases, lambda c, o: task_walls.append(o.task_wall_s), client)
        wall = time.perf_counter() - start
    return wall, sum(task_walls)


def main(argv: list[str]) -> int:
    runs = int(argv[argv.index("--runs") + 1]) if "--runs" in argv else 16
    cases = expand(sweep_spec_from_text(spec_text(runs)))
    results = {w: time_engine(cases, w) for w in (1, 2)}
    print(f"{runs} runs of paper-state-feedback (16 s simulated each), controller.fuzzy.gamma varied")
    print(f"{'workers':>8}{'wall [s]':>10}{'sum of runs [s]':>17}{'overhead / task [ms]':>22}")
    for workers, (wall, busy) in results.items():
        print(f"{workers:>8}{wall:>10.2f}{busy:>17.2f}{(wall * workers - busy) / runs * 1e3:>22.1f}")
    print(f"speedup 2 workers / 1 worker: {results[1][0] / results[2][0]:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
