"""A tune spec on this tree against the same tune on an earlier revision (default 48583c1: main when issue 37 was
filed, its "today"), one after the other in one run, each as a user runs it: ``afofc tune SPEC --trials N --workers W
--run-timeout 300`` (a trial over its budget would end the two tunes differently on a loaded machine), the earlier
one from a git worktree of that revision. Each tree first runs the spec's base preset for 0.1 s, so that its numba
cache is warm as a user's is after a first run, and neither tune pays a compile. With ``--rounds R`` the pair runs R
times, the order reversed each round (earlier, this, this, earlier, ...), so that a machine whose speed drifts over
the minutes of a tune weighs on both alike; each tree's best wall is kept.

Run: .venv/bin/python research/bench_tune_revisions.py [SPEC] [--against REV] [--trials N] [--workers W]
[--rounds R] [--out FILE]   (SPEC default specs/tune/ur10.yaml, the docs' UR10 tune; REV 48583c1; N 40; W 1, so that the
sampler draws the same trials in both: with more, its draws follow the trials' finishing order; FILE default
docs/results/peers/tune_revisions.md, which docs/benchmarks.md includes; R default 1)

Written: each tree's wall time, its best trial (the least objective among the trials with status ok) and
objective, the trials whose columns common to both files differ in anything but the timings (expected: none, the
runs being equal to the last bit), and the ratio.
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# the benchmarks' shared glue (timing, bench_tick)
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from bench_tune_forms import trials_differing
from timing import write_table

from afofc_drake.studies.rows import read_rows
from afofc_drake.studies.tune import load_tune_spec

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "results" / "peers" / "tune_revisions.md"


def _afofc(tree: Path, *words: str) -> float:
    """Wall time [s] of ``afofc WORDS`` run on ``tree``'s package (this interpreter, ``tree`` first on the path)."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "afofc_drake.cli", *words], cwd=tree, env=env, check=True,
                   stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def _best(rows: list[dict]) -> tuple[int, float]:
    """(trial, objective [rad]) of the least objective among the trials with status ok."""
    ok = [row for row in rows if row["status"] == "ok"]
    best = min(ok, key=lambda row: float(row["objective"]))
    return int(best["trial"]), float(best["objective"])


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("spec", nargs="?", default=str(ROOT / "specs" / "tune" / "ur10.yaml"))
    parser.add_argument("--against", default="48583c1")
    parser.add_argument("--trials", type=int, default=40)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--rounds", type=int, default=1)
    parser.add_argument("--out", default=str(OUT))
    args = parser.parse_args(argv)
    spec = Path(args.spec).resolve()
    base = load_tune_spec(spec).base
    load_start = os.getloadavg()[0]
    folder = Path(tempfile.mkdtemp(prefix="bench-tune-revisions-"))
    earlier = folder / "tree"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(earlier), args.against], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    trees = {args.against: earlier, "this tree": ROOT}
    results, rows, walls = {}, {}, {label: [] for label in trees}
    try:
        for label, tree in trees.items():
            _afofc(tree, "run", base, "--set", "duration=0.1", "--set", "steady_start=0.05", "--out",
                   str(folder / f"warm-{len(rows)}"))
            rows[label] = []
        for round_ in range(args.rounds):
            for label in (list(trees) if round_ % 2 == 0 else list(trees)[::-1]):
                out = folder / f"tune-{round_}-{list(trees).index(label)}"
                walls[label].append(_afofc(trees[label], "tune", str(spec), "--out", str(out), "--trials",
                                           str(args.trials), "--workers", str(args.workers), "--run-timeout", "300"))
                if round_ == 0:
                    rows[label] = read_rows(out / "trials.csv")
                print(f"round {round_}, {label}: {walls[label][-1]:.0f} s", flush=True)
        for label in trees:
            results[label] = (min(walls[label]), *_best(rows[label]))
            print(f"{label}: {results[label][0]:.0f} s, best trial {results[label][1]}, {results[label][2]:.4g} rad")
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(earlier)], check=False)
        shutil.rmtree(folder, ignore_errors=True)
    (old_label, new_label) = results
    differing = trials_differing(rows[old_label], rows[new_label])
    table = ["| code | wall [s] | walls of the rounds [s] | best trial | best objective [rad] |",
             "|---|---|---|---|---|"]
    for label, (wall, trial, value) in results.items():
        shown = f"`{label}`" if label != "this tree" else label
        rounds = ", ".join(f"{w:.0f}" for w in walls[label])
        table.append(f"| {shown} | {wall:.0f} | {rounds} | {trial} | {value:.4g} |")
    name = spec.relative_to(ROOT) if spec.is_relative_to(ROOT) else spec
    workers = f"{args.workers} worker{'s' if args.workers > 1 else ''}"
    ratio = results[old_label][0] / results[new_label][0]
    table += ["", (f"{len(rows[new_label])} trials of `{name}` on {workers}; trials differing in any common column but "
                   f"the timings: {differing}; `{old_label}`/this tree **{ratio:.2f}**.")]
    write_table(Path(args.out), table, f"`research/bench_tune_revisions.py --against {args.against} --trials "
                f"{args.trials} --workers {args.workers} --rounds {args.rounds}`, best of each tree, one tune after "
                "the other", load_start)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
