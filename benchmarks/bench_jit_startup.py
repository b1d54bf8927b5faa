"""The compiled kernels' start-up: a first run in a fresh process, with an empty numba cache and with a warm one.

Run: .venv/bin/python benchmarks/bench_jit_startup.py [PRESET] [--warm N]   (default ur5-output-feedback, N = 2)

Each line is a new Python process with NUMBA_CACHE_DIR set to one temporary folder: the first finds it empty and
compiles every kernel the loop calls (and writes them there), the next ones load them. Printed per process: the
import of the package, the first simulate of a 0.1 s run (where the kernels compile or load), and a second
simulate of the same run (nothing left to compile), of the first the seconds spent loading or compiling kernels
(``laws.kernel_cache.seconds_spent``), the kernels' cache hits and misses, and what the process told the terminal
about compiling (``laws.kernel_cache.load`` announces a compile with its duration). Then issue 37's two start-up
targets from these figures: the announced compile with an empty cache (<= 3 s), and a warm first run's excess over
the second (<= 0.2 s; the least over the warm processes, wall and CPU).
"""

import json
import os
import re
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
kernels_seconds = kernel_cache.seconds_spent()
loaded = kernel_cache.load(kernel_cache.warm_call(controller_kernel.controller_pass))  # 0: loaded by the run
simulate(scenario)
second, second_cpu = time.perf_counter(), time.process_time()
hits = sum(sum(k.stats.cache_hits.values()) for k in kernel_cache.HOT)
misses = sum(sum(k.stats.cache_misses.values()) for k in kernel_cache.HOT)
print(json.dumps({"import": imported - start, "first": first - imported, "second": second - first,
                  "cpu": [imported_cpu - start_cpu, first_cpu - imported_cpu, second_cpu - first_cpu],
                  "kernels": kernels_seconds, "hits": hits, "misses": misses, "loaded_after": loaded}))
"""
ANNOUNCED = re.compile(r"in ([0-9.]+) s;")


def fresh_processes(preset: str, warm: int = 2) -> list[dict]:
    """One fresh process with an empty numba cache, then ``warm`` with the cache it wrote: each one's figures (import,
    first and second run [s], their CPU times, the first run's seconds in kernels, cache hits and misses, and what it
    told the terminal)."""
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("empty cache", *["warm cache"] * warm):
            done = subprocess.run([sys.executable, "-c", CHILD, preset], env=env, cwd=cache, check=True,
                                  capture_output=True, text=True)
            r = json.loads(done.stdout.strip().splitlines()[-1])
            r["label"] = label
            r["said"] = [line for line in done.stderr.splitlines() if line.startswith("afofc: compiled")]
            rows.append(r)
    return rows


def targets(rows: list[dict]) -> dict:
    """Issue 37's start-up figures from ``fresh_processes``: the compile the empty-cache process announced [s] (None:
    it announced none), and the least first - second of the warm processes, wall and CPU [s]."""
    empty, *warm = rows
    announced = [float(m.group(1)) for line in empty["said"] for m in [ANNOUNCED.search(line)] if m]
    return {"compile": sum(announced) if announced else None,
            "warm_excess": min(r["first"] - r["second"] for r in warm),
            "warm_excess_cpu": min(r["cpu"][1] - r["cpu"][2] for r in warm),
            "warm_kernels": min(r["kernels"] for r in warm)}


def main(argv: list[str]) -> int:
    warm = int(argv[argv.index("--warm") + 1]) if "--warm" in argv else 2
    names = [a for i, a in enumerate(argv) if not a.startswith("--") and (i == 0 or argv[i - 1] != "--warm")]
    preset = names[0] if names else "ur5-output-feedback"
    print(f"{preset}, 0.1 s runs, each line a fresh process (seconds); load average {os.getloadavg()[0]:.1f}")
    rows = fresh_processes(preset, warm)
    for r in rows:
        print(f"  {r['label']:<12} import {r['import']:5.2f}  first run {r['first']:5.2f}  second run {r['second']:5.2f}"
              f"  first - second {r['first'] - r['second']:5.2f}  (kernels {r['kernels']:5.2f})  kernel cache hits "
              f"{r['hits']}, misses {r['misses']}")
        cpu = r["cpu"]
        print(f"  {'':<12} (CPU    {cpu[0]:5.2f}  first run {cpu[1]:5.2f}  second run {cpu[2]:5.2f}  first - second "
              f"{cpu[1] - cpu[2]:5.2f}: the figures that a loaded machine leaves alone)")
        for line in r["said"]:
            print(f"    the terminal said: {line}")
    t = targets(rows)
    compile_figure = "none announced" if t["compile"] is None else f"{t['compile']:.1f} s"
    print(f"targets: empty cache, the announced compile {compile_figure} (<= 3 s); warm cache, first - second "
          f"{t['warm_excess']:+.2f} s (CPU {t['warm_excess_cpu']:+.2f} s; <= 0.2 s), of which loading the kernels "
          f"{t['warm_kernels']:.2f} s; load average now {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
