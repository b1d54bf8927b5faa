"""The Drake loops against hand-written peers, and the sampled form against the continuous one, in one run.

Run: .venv/bin/python benchmarks/bench_peers.py [--repeat N]   (best of N, default 3)

1. ur5-output-feedback in Drake (``simulate``, build excluded) against numpy_peer.py (numpy + Pinocchio's ABA, the
   same law and the same fixed RK3 steps), with their largest difference in q.
2. paper-output-feedback (continuous, error-controlled) against scipy's RK45 at equal accuracy (the loosest
   tolerance whose error against scipy at 1e-10 is no larger than Drake's; bench_closed_loop.py).
3. paper-output-feedback sampled at 1 kHz against its continuous run.
Ratios are the figures to read: the machine is shared, so absolute seconds move from run to run.
"""

import sys
import time

import numpy as np
from bench_closed_loop import best_run, scipy_equal_accuracy
from numpy_peer import peer_loop

from afofc_drake.scenario import load_scenario


def best_wall(fn, repeat: int) -> tuple[float, object]:
    best, value = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - start)
    return best, value


def main(argv: list[str]) -> int:
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
    scenario = load_scenario("ur5-output-feedback")
    drake = best_run("ur5-output-feedback", repeat)
    run_peer, _ = peer_loop(scenario)
    peer_wall, q_peer = best_wall(run_peer, repeat)
    index = np.rint(drake.arrays["t"] / scenario.simulator.max_step_size).astype(int)
    agreement = float(np.max(np.abs(q_peer[index] - drake.arrays["q"])))
    drake_wall = drake.metrics["wall_time_s"]
    print(f"ur5-output-feedback: Drake {drake_wall:.3f} s, numpy + Pinocchio peer {peer_wall:.3f} s, "
          f"peer/Drake {peer_wall / drake_wall:.2f} (max |q_peer - q_drake| = {agreement:.1e} rad)", flush=True)

    continuous = best_run("paper-output-feedback", repeat)
    drake_err, tol, err, scipy_wall, nfev = scipy_equal_accuracy(continuous, repeat)
    wall = continuous.metrics["wall_time_s"]
    print(f"paper-output-feedback: Drake {wall:.3f} s (error {drake_err:.1e} rad), scipy RK45 at {tol:.0e} "
          f"{scipy_wall:.3f} s (error {err:.1e} rad, {nfev} evaluations), scipy/Drake {scipy_wall / wall:.2f}",
          flush=True)

    sampled = best_run("paper-output-feedback", repeat, ["sampling.period=0.001"])
    sampled_wall = sampled.metrics["wall_time_s"]
    print(f"paper-output-feedback sampled at 1 kHz: {sampled_wall:.3f} s against the continuous {wall:.3f} s, "
          f"sampled/continuous {sampled_wall / wall:.2f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
