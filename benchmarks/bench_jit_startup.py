"""The compiled kernels' start-up: a first run in a fresh process, with an empty numba cache and with a warm one.

Run: .venv/bin/python benchmarks/bench_jit_startup.py [PRESET]   (default ur5-output-feedback)

Each line is a new Python process with NUMBA_CACHE_DIR set to one temporary folder: the first finds it empty and
compiles every kernel the loop calls (and writes them there), the next ones load them. Printed per process: the
import of the package, the first simulate of a 0.1 s run (where the kernels compile or load), and a second
simulate of the same run (nothing left to compile), and the kernels' cache hits and misses.
"""

import json
import os
import subprocess
import sys
import tempfile

CHILD = r"""
import json, sys, time
start = time.perf_counter()
from afofc_drake.laws import kernels
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate
imported = time.perf_counter()
scenario = load_scenario(sys.argv[1], ["duration=0.1", "steady_start=0.05"])
simulate(scenario)
first = time.perf_counter()
simulate(scenario)
second = time.perf_counter()
hits = sum(sum(k.stats.cache_hits.values()) for k in kernels.KERNELS)
misses = sum(sum(k.stats.cache_misses.values()) for k in kernels.KERNELS)
print(json.dumps({"import": imported - start, "first": first - imported, "second": second - first,
                  "hits": hits, "misses": misses}))
"""


def main(argv: list[str]) -> int:
    preset = argv[0] if argv else "ur5-output-feedback"
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        print(f"{preset}, 0.1 s runs, each line a fresh process (seconds)")
        for label in ("empty cache", "warm cache", "warm cache"):
            out = subprocess.run([sys.executable, "-c", CHILD, preset], env=env, check=True, capture_output=True,
                                 text=True).stdout
            r = json.loads(out.strip().splitlines()[-1])
            print(f"  {label:<12} import {r['import']:5.2f}  first run {r['first']:5.2f}  second run {r['second']:5.2f}"
                  f"  kernel cache hits {r['hits']}, misses {r['misses']}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
