"""Pruning against none: the same tune spec run twice in one run, with its pruner and without, on the engine.

Run: .venv/bin/python research/bench_pruning.py SPEC [--pruner KIND:PERCENTILE:WARMUP[:WINDOW[:RULES]]]
        [--trials N] [--workers W] [--out FOLDER]

The pruner is the spec's, or ``--pruner`` (e.g. ``percentile:50:5``, or ``percentile:40:5:0.5`` for reports over
each period's second half). RULES is ``both`` (the default: mid-run reports and the bound of finished conditions),
``mid-run`` or ``bound``. The second run is the same spec with ``pruner: {kind: none}``. With
``--side-by-side`` the two tunes run at the same time, each in its own process on W workers (``--workers``,
default 1), so that a shared machine's load, which drifts over a tune's minutes, weighs on both alike. Prints
each run's wall time, its best objective and its pruned trials, and the ratios: machines here are shared, so
compare the ratios of one run. The two tune folders are kept under
FOLDER (default: a temporary folder) with their trials.csv and report.html.
"""

import argparse
import dataclasses
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from afofc_drake.studies.rows import read_rows
from afofc_drake.studies.tune import PrunerConfig, load_tune_spec, run_tune

RUNS = ("pruned", "unpruned")


def run_one(spec, name: str, out: Path, workers: int | None) -> dict:
    """One tune of the spec, with its pruner ("pruned") or none, into out/NAME; its figures, also in out/NAME.json."""
    pruner = spec.pruner if name == "pruned" else PrunerConfig(kind="none")
    start = time.perf_counter()
    summary = run_tune(dataclasses.replace(spec, pruner=pruner), out / name, workers=workers)
    rows = read_rows(out / name / "trials.csv")
    result = {"wall_s": time.perf_counter() - start, "best": summary.best_value,
              "pruned": sum(r["status"] == "pruned" for r in rows), "trials": len(rows), "workers": workers}
    print(f"{name:>9}: {result['trials']} trials ({result['pruned']} pruned) in {result['wall_s']:.0f} s, best "
          f"{summary.best_value:.4g} rad", flush=True)
    (out / f"{name}.json").write_text(json.dumps(result, indent=2) + "\n")
    return result


def same_draws(spec, out: Path) -> int:
    """How many trials, from the first, drew the same parameters in both tunes: how long pruning left the
    sampler's path unchanged."""
    pruned, unpruned = (read_rows(out / name / "trials.csv") for name in RUNS)
    count = 0
    for a, b in zip(pruned, unpruned):
        if any(a[key] != b[key] for key in spec.space):
            break
        count += 1
    return count


def _workers(count: int) -> str:
    return f"{count} worker{'s' if count > 1 else ''}"


RULES = {"both": (True, True), "mid-run": (True, False), "bound": (False, True)}  # -> (mid_run, bound)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("spec")
    parser.add_argument("--pruner", default=None, help="KIND:PERCENTILE:WARMUP[:WINDOW[:RULES]], e.g. "
                        "percentile:50:5 or percentile:40:5:1:bound")
    parser.add_argument("--trials", type=int, default=None)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--out", default=None)
    parser.add_argument("--side-by-side", action="store_true", help="run both tunes at once, one process each")
    parser.add_argument("--only", choices=RUNS, help=argparse.SUPPRESS)  # one side of --side-by-side
    args = parser.parse_args()
    spec = load_tune_spec(args.spec)
    if args.pruner:
        given = args.pruner.split(":")
        kind, percentile, warmup, window, rules = given + ["50", "5", "1", "both"][len(given) - 1:]  # the defaults
        if rules not in RULES:
            raise SystemExit(f"--pruner: RULES must be one of {tuple(RULES)}, got {rules!r}")
        spec.pruner = PrunerConfig(kind=kind, percentile=float(percentile), warmup_trials=int(warmup),
                                   window=float(window), mid_run=RULES[rules][0], bound=RULES[rules][1])
        spec.pruner.validate("--pruner")
    if spec.pruner.kind == "none":
        raise SystemExit(f"{args.spec}: give the spec a pruner (pruner: {{kind: percentile, ...}}) or --pruner")
    if args.trials:
        spec.trials = args.trials
    out = Path(args.out or tempfile.mkdtemp(prefix="bench-pruning-"))
    if args.side_by_side:
        workers = args.workers or 1
        argv = [sys.argv[0], *[a for a in sys.argv[1:] if a != "--side-by-side"], "--out", str(out)]
        children = [subprocess.Popen([sys.executable, *argv, "--workers", str(workers), "--only", name])
                    for name in RUNS]
        if any(child.wait() for child in children):
            raise SystemExit("a side of the benchmark failed (its output is above)")
        results = {name: json.loads((out / f"{name}.json").read_text()) for name in RUNS}
        mode = f"side by side, {_workers(workers)} each"
    else:
        results = {name: run_one(spec, name, out, args.workers) for name in ((args.only,) if args.only else RUNS)}
        if args.only:
            return
        mode = f"one after the other, {_workers(args.workers or os.cpu_count())}"
    p, u = results["pruned"], results["unpruned"]
    results["same_draws"] = same_draws(spec, out)
    results["speedup"] = u["wall_s"] / p["wall_s"]
    results["best_ratio"] = p["best"] / u["best"]
    print(f"pruning: {results['speedup']:.2f}x faster, best {results['best_ratio']:.3f} x the unpruned best; the first "
          f"{results['same_draws']} trials drew the same parameters in both")
    (out / "bench_pruning.json").write_text(json.dumps({"spec": args.spec, "pruner": dataclasses.asdict(spec.pruner),
                                                        "mode": mode, "steady_bound": True,  # the bound covers the running steady window
                                                        **results}, indent=2) + "\n")
    print(f"wrote {out}/bench_pruning.json")


if __name__ == "__main__":
    main()
