"""Pruning against none: the same tune spec run twice in one run, with its pruner and without, on the engine.

Run: .venv/bin/python benchmarks/bench_pruning.py SPEC [--pruner KIND:PERCENTILE:WARMUP[:WINDOW]] [--trials N]
        [--workers W] [--out FOLDER]

The pruner is the spec's, or ``--pruner`` (e.g. ``percentile:50:5``, or ``percentile:40:5:0.5`` for reports over
each period's second half); the second run is the same spec with
``pruner: {kind: none}``. Prints each run's wall time, its best objective and its pruned trials, and the
ratios: machines here are shared, so compare the ratios of one run. The two tune folders are kept under
FOLDER (default: a temporary folder) with their trials.csv and report.html.
"""

import argparse
import dataclasses
import json
import tempfile
import time
from pathlib import Path

from afofc_drake.studies.engine import read_rows
from afofc_drake.studies.tune import PrunerConfig, load_tune_spec, run_tune


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("spec")
    parser.add_argument("--pruner", default=None, help="KIND:PERCENTILE:WARMUP[:WINDOW], e.g. percentile:50:5")
    parser.add_argument("--trials", type=int, default=None)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    spec = load_tune_spec(args.spec)
    if args.pruner:
        given = args.pruner.split(":")
        kind, percentile, warmup, window = given + ["50", "5", "1"][len(given) - 1:]  # the defaults of what is left
        spec.pruner = PrunerConfig(kind=kind, percentile=float(percentile), warmup_trials=int(warmup),
                                   window=float(window))
        spec.pruner.validate("--pruner")
    if spec.pruner.kind == "none":
        raise SystemExit(f"{args.spec}: give the spec a pruner (pruner: {{kind: percentile, ...}}) or --pruner")
    if args.trials:
        spec.trials = args.trials
    out = Path(args.out or tempfile.mkdtemp(prefix="bench-pruning-"))
    results = {}
    for name, pruner in (("pruned", spec.pruner), ("unpruned", PrunerConfig(kind="none"))):
        start = time.perf_counter()
        summary = run_tune(dataclasses.replace(spec, pruner=pruner), out / name, workers=args.workers)
        rows = read_rows(out / name / "trials.csv")
        results[name] = {"wall_s": time.perf_counter() - start, "best": summary.best_value,
                         "pruned": sum(r["status"] == "pruned" for r in rows), "trials": len(rows)}
        print(f"{name:>9}: {results[name]['trials']} trials ({results[name]['pruned']} pruned) in "
              f"{results[name]['wall_s']:.0f} s, best {summary.best_value:.4g} rad", flush=True)
    p, u = results["pruned"], results["unpruned"]
    results["speedup"] = u["wall_s"] / p["wall_s"]
    results["best_ratio"] = p["best"] / u["best"]
    print(f"pruning: {results['speedup']:.2f}x faster, best {results['best_ratio']:.3f} x the unpruned best")
    (out / "bench_pruning.json").write_text(json.dumps({"spec": args.spec, "pruner": dataclasses.asdict(spec.pruner),
                                                        **results}, indent=2) + "\n")
    print(f"wrote {out}/bench_pruning.json")


if __name__ == "__main__":
    main()
