"""The compiled kernels' start-up: a first run in a fresh process, with an empty numba cache and with a warm one.

Run: .venv/bin/python benchmarks/bench_jit_startup.py [PRESET]   (default ur5-output-feedback)

Each line is a new Python process with NUMBA_CACHE_DIR set to one temporary folder: the first finds it empty and
compiles every kernel the loop calls (and writes them there), the next ones load them. Printed per process: the
import of the package, the first simulate of a 0.1 s run (where the kernels compile or load), and a second
simulate of the same run (nothing left to compile), the kernels' cache hits and misses, and what the process told
the terminal about compiling (``laws.kernel_cache.load`` announces a compile with its duration).
"""

import json
import os
import subprocess
import sys
import tempfile

CHILD = r"""
import json, sys, time
start, start_cpu = time.perf_counter(), time.process_time()
from afofc_drake.laws import controller_kernel, kernel_cache
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate
imported, imported_cpu = time.perf_counter(), time.process_time()
scenario = load_scenario(sys.argv[1], ["duration=0.1", "steady_start=0.05"])
simulate(scenario)
first, first_cpu = time.perf_counter(), time.process_time()
loaded = kernel_cache.load(controller_kernel.warm_call())  # 0: the first run loaded it
simulate(scenario)
second, second_cpu = time.perf_counter(), time.process_time()
hits = sum(sum(k.stats.cache_hits.values()) for k in kernel_cache.HOT)
misses = sum(sum(k.stats.cache_misses.values()) for k in kernel_cache.HOT)
print(json.dumps({"import": imported - start, "first": first - imported, "second": second - first,
                  "cpu": [imported_cpu - start_cpu, first_cpu - imported_cpu, second_cpu - first_cpu], "hits": hits, "misses": misses, "loaded_after": loaded}))
"""


def fresh_processes(preset: str) -> list[dict]:
    """One fresh process with an empty numba cache, then two with the cache it wrote: each one's figures (import,
    first and second run [s], their CPU times, cache hits and misses, and what it told the terminal)."""
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("empty cache", "warm cache", "warm cache"):
            done = subprocess.run([sys.executable, "-c", CHILD, preset], env=env, cwd=cache, check=True,
                                  capture_output=True, text=True)
            r = json.loads(done.stdout.strip().splitlines()[-1])
            r["label"] = label
            r["said"] = [line for line in done.stderr.splitlines() if line.startswith("afofc: compiled")]
            rows.append(r)
    return rows


def main(argv: list[str]) -> int:
    preset = argv[0] if argv else "ur5-output-feedback"
    print(f"{preset}, 0.1 s runs, each line a fresh process (seconds)")
    for r in fresh_processes(preset):
        print(f"  {r['label']:<12} import {r['import']:5.2f}  first run {r['first']:5.2f}  second run {r['second']:5.2f}"
              f"  first - second {r['first'] - r['second']:5.2f}  kernel cache hits {r['hits']}, misses {r['misses']}")
        cpu = r["cpu"]
        print(f"  {'':<12} (CPU    {cpu[0]:5.2f}  first run {cpu[1]:5.2f}  second run {cpu[2]:5.2f}  first - second "
              f"{cpu[1] - cpu[2]:5.2f}: the figures that a loaded machine leaves alone)")
        for line in r["said"]:
            print(f"    the terminal said: {line}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
