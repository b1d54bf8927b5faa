"""Wall time and real-time factor of the four presets, and of the scipy version of the same loop.

Run: .venv/bin/python benchmarks/bench_closed_loop.py [--repeat N]
For each preset: best-of-N wall time of `simulate` (build excluded, Drake Simulator only) and the
real-time factor (16 s simulated / wall time). For the paper presets, the same loop as one numpy
right-hand side (afofc_drake.verification) is integrated by scipy's solve_ivp at "equal accuracy":
the loosest tolerance (RK45, rtol = atol from 1e-4 down) whose max |q - q_ref| is no larger than
Drake's, q_ref being scipy at 1e-10. All in one run, so the ratios are comparable; absolute
seconds depend on the (shared, noisy) machine.
"""

import sys
import time

import numpy as np

from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

PRESETS = ["paper-state-feedback", "paper-output-feedback", "tuned-state-feedback", "tuned-output-feedback"]


def best_run(name, repeat):
    runs = [simulate(load_scenario(name)) for _ in range(repeat)]
    return min(runs, key=lambda r: r.metrics["wall_time_s"])


def scipy_equal_accuracy(run):
    from afofc_drake.verification import simulate_scipy

    t = run.arrays["t"]
    q_ref, _ = simulate_scipy(run.scenario, t, rtol=1e-10, atol=1e-10)
    drake_err = float(np.max(np.abs(run.arrays["q"] - q_ref)))
    for tol in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9):
        start = time.perf_counter()
        q, info = simulate_scipy(run.scenario, t, rtol=tol, atol=tol, method="RK45")
        wall = time.perf_counter() - start
        err = float(np.max(np.abs(q - q_ref)))
        if err <= drake_err:
            return drake_err, tol, err, wall, info["nfev"]
    return drake_err, None, err, wall, info["nfev"]


def main():
    repeat = int(sys.argv[sys.argv.index("--repeat") + 1]) if "--repeat" in sys.argv else 3
    print(f"{'preset':<24}{'wall [s]':>10}{'RTF':>8}{'steps':>8}{'f evals':>9}")
    results = {}
    for name in PRESETS:
        run = best_run(name, repeat)
        results[name] = run
        m = run.metrics
        print(f"{name:<24}{m['wall_time_s']:10.3f}{m['real_time_factor']:8.1f}"
              f"{m['integrator']['num_steps_taken']:8d}{m['integrator']['num_derivative_evaluations']:9d}", flush=True)
    print()
    print(f"{'scipy, equal accuracy':<24}{'Drake err':>11}{'tol':>8}{'scipy err':>11}{'wall [s]':>10}{'f evals':>9}"
          f"{'scipy/Drake':>13}")
    for name in PRESETS[:2]:
        run = results[name]
        drake_err, tol, err, wall, nfev = scipy_equal_accuracy(run)
        ratio = wall / run.metrics["wall_time_s"]
        tol_text = f"{tol:.0e}" if tol else "none"
        print(f"{name:<24}{drake_err:11.2e}{tol_text:>8}{err:11.2e}{wall:10.3f}{nfev:9d}{ratio:13.2f}", flush=True)


if __name__ == "__main__":
    main()
