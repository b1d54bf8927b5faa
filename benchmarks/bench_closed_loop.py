"""Wall time and real-time factor of the four presets, and of the scipy version of the same loop.

Run: .venv/bin/python benchmarks/bench_closed_loop.py [--repeat N]
For each preset: best-of-N wall time of `simulate` (build excluded, Drake Simulator only) and the
real-time factor (16 s simulated / wall time). For the paper presets, the same loop as one numpy
right-hand side (afofc_drake.verification) is integrated by scipy's solve_ivp at "equal accuracy":
the loosest tolerance (RK45, rtol = atol from 1e-4 down) whose max |q - q_ref| is no larger than
Drake's, q_ref being scipy at 1e-10. Last, a framework floor: the same diagram shape with Python
systems that compute nothing, which bounds the real-time factor any controller of this structure
can reach with these integrator settings. All in one run, so the ratios are comparable; absolute
seconds depend on the (shared, noisy) machine.
"""

import sys
import time

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import ContinuousStateIndex, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Adder, LogVectorOutput

from afofc_drake.diagrams.closed_loop import LOGGED_SIGNALS
from afofc_drake.models.robots import make_plant
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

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


def framework_floor(run):
    """The same plant, state sizes (reference 4, observer 4, Theta 1250, theta_s 1), callbacks and
    loggers with Python systems that compute nothing, on the same integrator settings: what the
    Drake framework costs before any controller maths. Returns (wall [s], derivative evaluations)."""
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
    for _ in range(len(LOGGED_SIGNALS)):
        LogVectorOutput(plant.get_state_output_port(), builder, publish_period=run.scenario.log_period)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    ApplySimulatorConfig(run.scenario.simulator, simulator)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(run.scenario.duration)
    return time.perf_counter() - start, simulator.get_integrator().get_num_derivative_evaluations()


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
    print()
    run = results["paper-output-feedback"]
    wall, evals = min(framework_floor(run) for _ in range(repeat))
    per_eval_floor = wall / evals * 1e6
    per_eval = run.metrics["wall_time_s"] / run.metrics["integrator"]["num_derivative_evaluations"] * 1e6
    print("framework floor (same state sizes, callbacks and loggers; Python systems that compute nothing):")
    print(f"  {wall:.3f} s, RTF {run.scenario.duration / wall:.1f}, {per_eval_floor:.0f} us per derivative evaluation;"
          f" paper-output-feedback: {per_eval:.0f} us, ratio {per_eval / per_eval_floor:.2f}")


if __name__ == "__main__":
    main()
