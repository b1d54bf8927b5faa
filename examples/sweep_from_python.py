"""A sweep from Python: a grid over the observer's eps on a local Dask cluster, its rows read back.

    .venv/bin/python examples/sweep_from_python.py [--out results/example-sweep] [--duration 2]

The same spec as a YAML file runs with ``afofc sweep SPEC --out F``; the folder is resumable either way.
"""

import argparse

from afofc_drake.results.files import SWEEP_CSV
from afofc_drake.studies.sweep import read_rows, run_sweep, sweep_spec_from_text


def main(argv=None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default="results/example-sweep")
    parser.add_argument("--duration", type=float, default=2.0)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    spec = sweep_spec_from_text(f"""
base: paper-output-feedback
set: ["duration={args.duration}", "steady_start={args.duration / 2}"]
grid:
  observer.eps: [0.02, 0.01, 0.005]
""")
    summary = run_sweep(spec, args.out, workers=args.workers, progress=False)
    rows = read_rows(summary.folder / SWEEP_CSV)
    for row in sorted(rows, key=lambda r: r["run"]):
        print(f"{row['run']}: observer.eps = {row['observer.eps']}, {row['status']}, "
              f"steady RMS q1 = {float(row['steady_rms_q1']):.3g} rad")
    return rows


if __name__ == "__main__":
    main()
