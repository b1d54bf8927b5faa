"""The Drake loops against hand-written peers, and the sampled form against the continuous one, in one run.

Run: .venv/bin/python benchmarks/bench_peers.py [--repeat N]   (best of N, default 3)

1. ur5-output-feedback in Drake (``simulate``, build excluded) against numpy_peer.py (numpy + Pinocchio's ABA, the
   same law and the same fixed RK3 steps), with their largest difference in q, and the Simulator's floor for
   this loop (its plant, state size and loggers with no controller and no Python).
2. paper-output-feedback (continuous, error-controlled) against scipy's RK45 at equal accuracy (the loosest
   tolerance whose error against scipy at 1e-10 is no larger than Drake's; bench_closed_loop.py), and the
   Simulator's floor for it, flat and with the state nested one Diagram deeper.
3. paper-output-feedback sampled at 1 kHz against its continuous run.
Ratios are the figures to read: the machine is shared, so absolute seconds move from run to run.
"""

import sys
import time

import numpy as np
from bench_closed_loop import _timed_run, best_run, scipy_equal_accuracy
from numpy_peer import peer_loop
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Integrator

from afofc_drake.diagrams.plant import add_plant
from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.scenario import load_scenario


def best_wall(fn, repeat: int) -> tuple[float, object]:
    best, value = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - start)
    return best, value


def cpp_floor(run, nested: bool = False) -> float:
    """Wall time [s] of the same plant, the same continuous state size as the loop (a C++ Integrator holding
    the controller's and the reference's part) and as many loggers, on the same integrator settings, with no
    controller and no Python: what the Simulator costs for this loop before any block computes anything.
    ``nested``: that Integrator inside a Diagram of its own, as the fuzzy controller's Theta is in the loop
    (each state element is then reached through one more level of Drake's Supervector)."""
    scenario = run.scenario
    loop_states = make_closed_loop_diagram(scenario).diagram.CreateDefaultContext().num_continuous_states()
    builder = DiagramBuilder()
    plant = add_plant(builder, scenario.plant, home=scenario.home).plant
    size = loop_states - plant.num_multibody_states()
    inner = DiagramBuilder() if nested else builder
    held = inner.AddSystem(Integrator(size))
    rate = inner.AddSystem(ConstantVectorSource(np.zeros(size)))
    inner.Connect(rate.get_output_port(), held.get_input_port())
    if nested:
        inner.ExportOutput(held.get_output_port(), "y")
        builder.AddSystem(inner.Build())
    torque = builder.AddSystem(ConstantVectorSource(np.zeros(plant.num_actuators())))
    builder.Connect(torque.get_output_port(), plant.get_actuation_input_port())
    return _timed_run(builder, plant, run)[0]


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
    floor = min(cpp_floor(drake) for _ in range(repeat))
    print(f"  the Simulator alone on this loop's plant, state size and loggers, no Python: {floor:.3f} s "
          f"(peer/floor {peer_wall / floor:.2f})", flush=True)

    continuous = best_run("paper-output-feedback", repeat)
    drake_err, tol, err, scipy_wall, nfev = scipy_equal_accuracy(continuous, repeat)
    wall = continuous.metrics["wall_time_s"]
    print(f"paper-output-feedback: Drake {wall:.3f} s (error {drake_err:.1e} rad), scipy RK45 at {tol:.0e} "
          f"{scipy_wall:.3f} s (error {err:.1e} rad, {nfev} evaluations), scipy/Drake {scipy_wall / wall:.2f}",
          flush=True)

    flat, nested = (min(cpp_floor(continuous, nested) for _ in range(repeat)) for nested in (False, True))
    print(f"  the Simulator alone on this loop's plant, state size and loggers, no Python: {flat:.3f} s; with the "
          f"state nested one Diagram deeper: {nested:.3f} s", flush=True)

    sampled = best_run("paper-output-feedback", repeat, ["sampling.period=0.001"])
    sampled_wall = sampled.metrics["wall_time_s"]
    print(f"paper-output-feedback sampled at 1 kHz: {sampled_wall:.3f} s against the continuous {wall:.3f} s, "
          f"sampled/continuous {sampled_wall / wall:.2f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
