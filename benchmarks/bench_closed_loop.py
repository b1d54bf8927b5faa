"""Wall time and real-time factor of the four presets, and of the scipy version of the same loop.

Run: .venv/bin/python benchmarks/bench_closed_loop.py [--repeat N] [--duration S]   (S default 16, the presets' own)
For each preset: best-of-N wall time of `simulate` (build excluded, Drake Simulator only) and the
real-time factor (16 s simulated / wall time). For the paper presets, the same loop as one numpy
right-hand side (scipy_loop) is integrated by scipy's solve_ivp at "equal accuracy":
the loosest tolerance (RK45, rtol = atol from 1e-4 down) whose max |q - q_ref| is no larger than
Drake's, q_ref being scipy at 1e-10, timed best-of-N as well. Last, floors with the same state sizes, loggers
and integrator settings: Python systems that compute nothing (the framework's cost with these
callbacks), the fused loop's shape (the states in C++ Integrators and one Python block, computing nothing, between
Theta and its rate and the torque, as ``controller_law`` sits), and no Python at all (Drake Integrator primitives hold the states: the integrator's own
vector work on the 1266-element Diagram state, which bounds what any controller of this size can reach). All in one run, so the ratios are comparable; absolute
seconds depend on the (shared, noisy) machine.
"""

import sys
import time
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import ContinuousStateIndex, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Adder, ConstantVectorSource, Demultiplexer, Integrator, LogVectorOutput

from afofc_drake.models.robots import make_plant
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import apply_simulator_config, simulate

PRESETS = ["paper-state-feedback", "paper-output-feedback", "tuned-state-feedback", "tuned-output-feedback"]


class _Idle(LeafSystem):
    """A Python LeafSystem with a given state size that computes nothing (zero derivatives)."""

    def __init__(self, num_states, num_inputs, num_outputs, feedthrough=True):
        super().__init__()
        self.u = self.DeclareVectorInputPort("u", num_inputs) if num_inputs else None
        self.DeclareContinuousState(num_states)
        self.zeros_x, self.zeros_y = np.zeros(num_states), np.zeros(num_outputs)
        if feedthrough:
            self.DeclareVectorOutputPort("y", num_outputs, self._output)
        else:
            self.DeclareStateOutputPort("y", ContinuousStateIndex(0))

    def _output(self, context, output):
        if self.u is not None:
            self.u.Eval(context)
        output.SetFromVector(self.zeros_y)

    def DoCalcTimeDerivatives(self, context, derivatives):
        if self.u is not None:
            self.u.Eval(context)
        derivatives.get_mutable_vector().SetFromVector(self.zeros_x)


STATE_SIZES = {"reference": 4, "observer": 4, "fuzzy_controller": 1250, "robust_term": 1}


def _timed_run(builder, plant, run):
    LogVectorOutput(plant.get_state_output_port(), builder, publish_period=run.scenario.log_period)  # the loop's one
    simulator = Simulator(builder.Build())
    apply_simulator_config(run.scenario.simulator, simulator)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(run.scenario.duration)
    integrator = simulator.get_integrator()
    return time.perf_counter() - start, integrator.get_num_derivative_evaluations(), integrator.get_num_steps_taken()


def framework_floor(run):
    """The same plant, state sizes (reference 4, observer 4, Theta 1250, theta_s 1), callbacks and
    loggers with Python systems that compute nothing, on the same integrator settings: what the
    Drake framework costs before any controller maths. Returns (wall [s], derivative evaluations, steps)."""
    builder = DiagramBuilder()
    plant = builder.AddSystem(make_plant())
    reference = builder.AddSystem(_Idle(4, 0, 4))
    observer = builder.AddSystem(_Idle(4, 4, 4, feedthrough=False))
    fuzzy = builder.AddSystem(_Idle(1250, 4, 2))
    robust = builder.AddSystem(_Idle(1, 4, 2))
    torque = builder.AddSystem(Adder(2, 2))
    builder.Connect(reference.get_output_port(), observer.get_input_port())
    builder.Connect(observer.get_output_port(), fuzzy.get_input_port())
    builder.Connect(observer.get_output_port(), robust.get_input_port())
    builder.Connect(fuzzy.get_output_port(), torque.get_input_port(0))
    builder.Connect(robust.get_output_port(), torque.get_input_port(1))
    builder.Connect(torque.get_output_port(), plant.get_actuation_input_port())
    return _timed_run(builder, plant, run)


def fused_floor(run):
    """The same plant, state sizes and loggers, every state in a C++ Integrator (as the fused loop holds Theta in
    ``fuzzy_controller`` and theta_s in ``robust_term``), and one Python block with no state that computes nothing
    from Theta: the torque, Theta's and theta_s's rates (zeros), split by a Demultiplexer, as ``controller_law``'s
    output is by ``controller_split``. Returns (wall [s], derivative evaluations, steps)."""
    builder = DiagramBuilder()
    plant = builder.AddSystem(make_plant())
    R, n = STATE_SIZES["fuzzy_controller"], 2
    theta = builder.AddSystem(Integrator(R))
    theta_s = builder.AddSystem(Integrator(1))
    law = builder.AddSystem(_Idle(0, R, n + R + 1))
    split = builder.AddSystem(Demultiplexer([n, R, 1]))
    builder.Connect(theta.get_output_port(), law.get_input_port())
    builder.Connect(law.get_output_port(), split.get_input_port())
    builder.Connect(split.get_output_port(0), plant.get_actuation_input_port())
    builder.Connect(split.get_output_port(1), theta.get_input_port())
    builder.Connect(split.get_output_port(2), theta_s.get_input_port())
    for name in ("reference", "observer"):
        held = builder.AddSystem(Integrator(STATE_SIZES[name]))
        rate = builder.AddSystem(ConstantVectorSource(np.zeros(STATE_SIZES[name])))
        builder.Connect(rate.get_output_port(), held.get_input_port())
    return _timed_run(builder, plant, run)


def cpp_floor(run, theta_size=STATE_SIZES["fuzzy_controller"]):
    """The same plant, state sizes and loggers with no Python at all (Drake Integrator primitives hold
    the states): the integrator's own work on a 1266-element Diagram state (16 with ``theta_size`` 1).
    Returns (wall [s], derivative evaluations, steps)."""
    builder = DiagramBuilder()
    plant = builder.AddSystem(make_plant())
    for name, size in STATE_SIZES.items():
        size = theta_size if name == "fuzzy_controller" else size
        held = builder.AddSystem(Integrator(size))
        rate = builder.AddSystem(ConstantVectorSource(np.zeros(size)))
        builder.Connect(rate.get_output_port(), held.get_input_port())
    torque = builder.AddSystem(ConstantVectorSource(np.zeros(2)))
    builder.Connect(torque.get_output_port(), plant.get_actuation_input_port())
    return _timed_run(builder, plant, run)


def best_run(name, repeat, overrides=()):
    runs = [simulate(load_scenario(name, list(overrides))) for _ in range(repeat)]
    return min(runs, key=lambda r: r.wall_time_s)


def scipy_equal_accuracy(run, repeat):
    """The loosest RK45 tolerance whose error is no larger than Drake's, and its best-of-``repeat`` wall time."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "integration"))  # the scipy loop lives with its tests
    from scipy_loop import simulate_scipy

    t = run.arrays["t"]
    q_ref, _ = simulate_scipy(run.scenario, t, rtol=1e-10, atol=1e-10)
    drake_err = float(np.max(np.abs(run.arrays["q"] - q_ref)))
    for tol in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9):
        walls = []
        for _ in range(repeat):
            start = time.perf_counter()
            q, info = simulate_scipy(run.scenario, t, rtol=tol, atol=tol, method="RK45")
            walls.append(time.perf_counter() - start)
            err = float(np.max(np.abs(q - q_ref)))
            if err > drake_err:
                break  # too loose: no need to time it again
        if err <= drake_err:
            return drake_err, tol, err, min(walls), info["nfev"]
    return drake_err, None, err, min(walls), info["nfev"]


def main():
    repeat = int(sys.argv[sys.argv.index("--repeat") + 1]) if "--repeat" in sys.argv else 3
    duration = float(sys.argv[sys.argv.index("--duration") + 1]) if "--duration" in sys.argv else 16.0
    short = [] if duration == 16.0 else [f"duration={duration}", f"steady_start={duration / 2}"]
    print(f"{'preset':<24}{'wall [s]':>10}{'RTF':>8}{'steps':>8}{'f evals':>9}")
    results = {}
    for name in PRESETS:
        run = best_run(name, repeat, short)
        results[name] = run
        m = run.to_dict()
        print(f"{name:<24}{m['wall_time_s']:10.3f}{m['real_time_factor']:8.1f}"
              f"{m['integrator']['num_steps_taken']:8d}{m['integrator']['num_derivative_evaluations']:9d}", flush=True)
    print()
    print(f"{'scipy, equal accuracy':<24}{'Drake err':>11}{'tol':>8}{'scipy err':>11}{'wall [s]':>10}{'f evals':>9}"
          f"{'scipy/Drake':>13}")
    for name in PRESETS[:2]:
        run = results[name]
        drake_err, tol, err, wall, nfev = scipy_equal_accuracy(run, repeat)
        ratio = wall / run.wall_time_s
        tol_text = f"{tol:.0e}" if tol else "none"
        print(f"{name:<24}{drake_err:11.2e}{tol_text:>8}{err:11.2e}{wall:10.3f}{nfev:9d}{ratio:13.2f}", flush=True)
    print()
    run = results["paper-output-feedback"]
    m = run.to_dict()
    per_step = m["wall_time_s"] / m["integrator"]["num_steps_taken"] * 1e6
    per_eval = m["wall_time_s"] / m["integrator"]["num_derivative_evaluations"] * 1e6
    print(f"per step and per derivative evaluation (paper-output-feedback: {per_step:.0f} us a step, "
          f"{per_eval:.0f} us an evaluation):")
    for label, floor in (("Python systems that compute nothing", framework_floor),
                         ("one Python block, states in C++ Integrators", fused_floor),
                         ("no Python at all (C++ Integrator primitives)", cpp_floor),
                         ("no Python, and Theta of 1 instead of 1250", lambda run: cpp_floor(run, theta_size=1))):
        wall, evals, steps = min(floor(run) for _ in range(repeat))
        print(f"  {label:<46} {wall:6.3f} s, {steps} steps, RTF {run.scenario.duration / wall:5.1f}, "
              f"{wall / steps * 1e6:4.0f} us a step, {wall / evals * 1e6:3.0f} us an evaluation; "
              f"at the preset's {m['integrator']['num_steps_taken']} steps: "
              f"{wall / steps * m['integrator']['num_steps_taken']:.3f} s")


if __name__ == "__main__":
    main()
