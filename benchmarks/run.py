"""The maintained speed benchmarks, by suite: each suite runs its scripts one after the other, each in a fresh process
(as each was measured: a benchmark's figures include its own imports and kernel loads), and each prints its own
ratios, the figures the docs cite (machines here are shared, so a ratio within one run is what to read).

Run: .venv/bin/python benchmarks/run.py SUITE [SUITE ...] [--quick] [--out DIR]
     .venv/bin/python benchmarks/run.py --list

``--quick``: short runs and one repeat (a smoke run: its figures are not the docs'); a step too long to shorten is
skipped. ``--out DIR``: where the steps that write a markdown table write it, at its path under docs/results/
(default: a new temporary folder, kept and named at the end, so that a run never rewrites a committed table;
``--out docs/results`` refreshes the committed tables, and only then run the steps whose script writes there
itself, bench_lcm.py and bench_lcm_realtime.py). Each script also runs on its own, with the options in its docstring.
"""

import argparse
import dataclasses
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "docs" / "results"


@dataclasses.dataclass(frozen=True)
class Step:
    """One script of a suite: ``args`` for the docs' run, ``quick`` for a smoke run (None: skipped under --quick).
    ``table``: the markdown table it writes, under the results folder, given as ``--out``; ``fixed``: the script
    writes its files under docs/results/ itself (no --out), so it runs only when that is the results folder."""

    script: str
    args: tuple[str, ...] = ()
    quick: tuple[str, ...] | None = ()
    table: str | None = None
    fixed: str | None = None
    page: str = "benchmarks.md"

    def command(self, quick: bool, out: Path | None) -> list[str]:
        words = [sys.executable, str(ROOT / "benchmarks" / self.script), *(self.quick if quick else self.args)]
        return words + (["--out", str(out / self.table)] if self.table else [])


SHORT = ("--repeat", "1", "--duration", "2")
SUITES = {
    "loop": (  # the closed loop's speed: presets, arms, the sampled and discrete forms, each reference kind
        Step("bench_closed_loop.py", quick=SHORT),
        Step("bench_arms.py", quick=("--repeat", "1", "--set", "duration=2", "--set", "steady_start=1"),
             page="presets.md"),
        Step("bench_sampled.py", quick=SHORT, page="sampled.md"),
        Step("bench_discrete.py", quick=SHORT),
        Step("bench_references.py", quick=("--repeat", "1", "--duration", "1"), table="tasks/bench.md",
             page="tasks.md"),
    ),
    "tick": (  # where an evaluation and a 1 kHz tick go
        Step("bench_tick.py", ("--repeat", "5"), SHORT, table="peers/tick.md"),
        Step("bench_tick.py", ("--blocks", "--repeat", "3"), None, table="peers/tick_blocks.md"),
        Step("bench_tick.py", ("--fold", "--against", "809cfd2", "--repeat", "5"), None, table="peers/tick_fold.md"),
        Step("bench_tick.py", ("--fold", "--against", "da224b5", "--repeat", "5"), None,
             table="peers/tick_one_call.md"),  # the sampled law's one input and one compiled call
        Step("bench_tick.py", ("--floor", "--repeat", "3"), None, table="peers/tick_floor.md"),
    ),
    "peers": (  # the loops against hand-written peers, the discrete form, the first run, Slotine-Li sampled
        Step("bench_peers.py", ("--repeat", "5"), ("--repeat", "1"), table="peers/peers.md"),
    ),
    "startup": (  # a fresh process's first run, empty and warm numba cache
        Step("bench_jit_startup.py", quick=("--warm", "1")),
    ),
    "sweep": (  # the sweep engine on 1 and 2 workers
        Step("bench_sweep.py", quick=("--runs", "2"), page="sweeps.md"),
    ),
    "lcm": (  # the arm and its controller as two processes (docs/results/lcm/ written by the scripts themselves)
        Step("bench_lcm.py", quick=None, fixed="lcm/", page="arm.md"),
        Step("bench_lcm_realtime.py", ("--repeat", "3", "--preset", "panda-output-feedback", "--driver", "!Panda {}",
                                       "--name", "realtime-panda-chain"), None, fixed="lcm/", page="arm.md"),
        Step("bench_lcm_realtime.py", ("--repeat", "3", "--name", "realtime-direct"), None, fixed="lcm/",
             page="arm.md"),
        Step("bench_lcm_realtime.py", ("--repeat", "3", "--preset", "arm-sines-output-feedback", "--name",
                                       "realtime-sines"), None, fixed="lcm/", page="arm.md"),
    ),
}


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("suites", nargs="*", metavar="SUITE", help=f"one of {', '.join(SUITES)}")
    parser.add_argument("--quick", action="store_true", help="short runs, one repeat: a smoke run")
    parser.add_argument("--out", type=Path, help="the results folder the tables go to (default: a temporary one)")
    parser.add_argument("--list", action="store_true", help="print each suite's commands and the pages citing them")
    args = parser.parse_args(argv)
    unknown = [name for name in args.suites if name not in SUITES]
    if unknown or not (args.suites or args.list):
        parser.error(f"no suite {unknown}; the suites: {', '.join(SUITES)}" if unknown else "give a SUITE or --list")
    if args.list:
        for name, steps in SUITES.items():
            print(f"{name}:")
            for step in steps:
                writes = step.table or step.fixed or "prints only"
                print(f"  {_said(step.command(False, RESULTS))}  ({writes}; docs/{step.page})")
        return 0
    committed = args.out is not None and args.out.resolve() == RESULTS
    if committed and args.quick:
        parser.error("--quick runs are smoke runs: they do not write docs/results/")
    tables = any(step.table for name in args.suites for step in SUITES[name])  # else no folder is needed
    out = args.out.resolve() if args.out else Path(tempfile.mkdtemp(prefix="benchmarks-")) if tables else None
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))}
    done = []  # (suite, the step's command, what became of it, the table it wrote)
    for name in args.suites:
        for step in SUITES[name]:
            if args.quick and step.quick is None:
                done.append((name, _said(step.command(False, out)), "skipped: no quick form", None))
                continue
            command = step.command(args.quick, out)
            if step.fixed and not committed:
                why = f"skipped: it writes docs/results/{step.fixed} itself (run with --out docs/results)"
                done.append((name, _said(command), why, None))
                continue
            print(f"\n== {name}: {_said(command)}   (cited on docs/{step.page})", flush=True)
            if step.table:
                (out / step.table).parent.mkdir(parents=True, exist_ok=True)
            start = time.perf_counter()
            code = subprocess.run(command, check=False, cwd=ROOT, env=env).returncode
            wrote = out / step.table if step.table and code == 0 else None
            done.append((name, _said(command), f"{time.perf_counter() - start:.0f} s, exit {code}", wrote))
    print("\n== summary")
    for name, said, outcome, wrote in done:
        print(f"  {name}: {said}: {outcome}" + (f"; its table: {wrote}" if wrote else ""))
    if any(wrote for *_, wrote in done) and not committed:
        print(f"(each table under {out} is at its committed one's path under docs/results/, to compare with it)")
    return 1 if any(", exit " in outcome and not outcome.endswith(" 0") for _, _, outcome, _ in done) else 0


def _said(command: list[str]) -> str:
    """A step's command as the docs write it: the script from the repository's root, no interpreter."""
    return " ".join(command[1:]).replace(f"{ROOT}/", "")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
