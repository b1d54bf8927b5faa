"""A tune spec run in both forms of the fuzzy controller, one after the other in one run: the fused loop (one Python
block) against ``controller.fused=false`` (a block each), the same trials expected to the last digit.

Run: .venv/bin/python research/bench_tune_forms.py [SPEC] [--trials N] [--workers W] [--out FILE]
(SPEC default specs/tune/ur10.yaml, the docs' UR10 tune; N default 40; W default 1; FILE default
docs/results/peers/tune_forms.md, which docs/benchmarks.md includes)

One worker by default: with more, the sampler's next draw depends on which running trials have finished, so the two
tunes' trials part ways as soon as their timings differ, and the best trials cannot be compared.

Each tune runs on the engine with a local cluster of W workers and a trial budget of 300 s (a trial over its budget
would end the two tunes differently on a loaded machine). Written: each form's wall time, its best trial and
objective, the trials whose every column but the timings differs between the two (expected: none), and the ratio.
The tune folders go to a temporary folder.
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
from timing import write_table

from afofc_drake.studies.rows import read_rows
from afofc_drake.studies.tune import load_tune_spec, run_tune

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "results" / "peers" / "tune_forms.md"
FORMS = {"blocks": "controller.fused=false", "fused": "controller.fused=true"}
TIMINGS = ("wall", "time")  # column names holding these are timings, which differ from run to run


def trials_differing(first: list[dict], second: list[dict]) -> int:
    """How many trials (row by row, the same count in both) differ in a column both files have, timings aside."""
    common = [key for key in first[0] if key in second[0] and not any(word in key for word in TIMINGS)]
    return sum(any(a[key] != b[key] for key in common) for a, b in zip(first, second, strict=True))


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("spec", nargs="?", default=str(ROOT / "specs" / "tune" / "ur10.yaml"))
    parser.add_argument("--trials", type=int, default=40)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--out", default=str(OUT))
    args = parser.parse_args(argv)
    base = load_tune_spec(args.spec)
    load_start = os.getloadavg()[0]
    folder = Path(tempfile.mkdtemp(prefix="bench-tune-forms-"))
    results, rows = {}, {}
    for form, setting in FORMS.items():
        spec = dataclasses.replace(base, set=[*base.set, setting], trials=args.trials)
        start = time.perf_counter()
        summary = run_tune(spec, folder / form, workers=args.workers, run_timeout=300.0)
        results[form] = (time.perf_counter() - start, summary)
        rows[form] = read_rows(folder / form / "trials.csv")
        print(f"{form}: {time.perf_counter() - start:.0f} s, best trial {summary.best_trial}, "
              f"{summary.best_value:.4g} rad", flush=True)
    differing = trials_differing(rows["blocks"], rows["fused"])
    table = ["| form | wall [s] | best trial | best objective [rad] |", "|---|---|---|---|"]
    for form, (wall, summary) in results.items():
        table.append(f"| {form} (`{FORMS[form]}`) | {wall:.0f} | {summary.best_trial} | {summary.best_value:.4g} |")
    (blocks, _), (fused, _) = results["blocks"], results["fused"]
    spec_name = Path(args.spec).resolve()
    spec_name = spec_name.relative_to(ROOT) if spec_name.is_relative_to(ROOT) else spec_name
    workers = f"{args.workers} worker{'s' if args.workers > 1 else ''}"
    summary_line = (f"{len(rows['fused'])} trials of `{spec_name}` on {workers}; trials differing in any column but "
                    f"the timings: {differing}; blocks/fused **{blocks / fused:.2f}**.")
    table += ["", summary_line]
    write_table(Path(args.out), table, f"`research/bench_tune_forms.py --trials {args.trials} --workers "
                f"{args.workers}`, one after the other", load_start)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
