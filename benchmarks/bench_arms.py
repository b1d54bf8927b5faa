"""Real-time factor of the arm presets, with the derivative evaluation cost split by block.

Run: .venv/bin/python benchmarks/bench_arms.py [--repeat N] [PRESET ...]
(default presets: ur5-output-feedback, double-pendulum-output-feedback)

For each preset: best-of-N wall time of the Drake Simulator (build excluded), the real-time factor
(simulated / wall), the integrator's steps and derivative evaluations. Then, at the state reached
at t = steady_start, the cost of one derivative evaluation: the whole diagram, and each block with
continuous state alone (a context of its own, inputs fixed to their values in the loop, the state
re-set before every call so that no cache is reused): the plant (C++ MultibodyPlant) and the
controller's Python LeafSystems. "framework" is the whole minus the blocks: the diagram's
plumbing (MatrixGains, multiplexers, saturation, state vectors). All in one run; compare ratios.
"""

import sys
import time

from timing import isolated_context, per_call_us

from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import make_simulator

PRESETS = ["ur5-output-feedback", "double-pendulum-output-feedback"]
# Block -> the output ports a derivative evaluation of the loop computes (Python callbacks; the state
# output ports x_desired, e_hat, theta_s and the plant's state are C++ views of the state).
BLOCKS = {"plant": [], "reference": [], "observer": [], "fuzzy_controller": ["tau_d"], "robust_term": ["tau_s"]}


def _whole_cost(diagram, context) -> float:
    derivatives = diagram.AllocateTimeDerivatives()
    x = context.get_continuous_state_vector().CopyToVector()

    def evaluate():
        context.SetContinuousState(x)  # invalidates every cache that depends on the state
        diagram.CalcTimeDerivatives(context, derivatives)

    return per_call_us(evaluate)


def _block_cost(diagram, root_context, name) -> float | None:
    """One block alone: its derivatives plus every output port, inputs fixed to the loop's values."""
    system = diagram.GetSubsystemByName(name) if diagram.HasSubsystemNamed(name) else None
    if system is None:
        return None
    alone = isolated_context(system, root_context)
    derivatives = system.AllocateTimeDerivatives()
    x = alone.get_continuous_state_vector().CopyToVector()
    outputs = [system.GetOutputPort(port) for port in BLOCKS[name]]

    def evaluate():
        alone.SetContinuousState(x)
        system.CalcTimeDerivatives(alone, derivatives)
        for port in outputs:
            port.Eval(alone)

    return per_call_us(evaluate)


def bench(name: str, repeat: int) -> dict:
    scenario = load_scenario(name)
    best = None
    for _ in range(repeat):
        loop = make_closed_loop_diagram(scenario)
        simulator = make_simulator(loop, scenario)
        simulator.Initialize()
        start = time.perf_counter()
        simulator.AdvanceTo(scenario.duration)
        wall = time.perf_counter() - start
        integrator = simulator.get_integrator()
        if best is None or wall < best["wall"]:
            best = {"wall": wall, "steps": integrator.get_num_steps_taken(),
                    "evaluations": integrator.get_num_derivative_evaluations()}
    loop = make_closed_loop_diagram(scenario)
    simulator = make_simulator(loop, scenario)
    simulator.Initialize()
    simulator.AdvanceTo(scenario.steady_start)
    context = simulator.get_mutable_context()
    best["whole_us"] = _whole_cost(loop.diagram, context)
    best["blocks_us"] = {b: _block_cost(loop.diagram, context, b) for b in BLOCKS}
    best["rtf"] = scenario.duration / best["wall"]
    best["joints"] = loop.num_joints
    best["consequents"] = loop.subsystem("fuzzy_controller").get_output_port(1).size()
    return best


def main(argv: list[str]) -> int:
    repeat = 3
    if "--repeat" in argv:
        i = argv.index("--repeat")
        repeat = int(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    names = argv or PRESETS
    print(f"best of {repeat}; per-evaluation costs in microseconds")
    print(f"{'preset':<34}{'joints':>7}{'Theta':>7}{'wall [s]':>10}{'RTF':>7}{'steps':>8}{'evals':>8}"
          f"{'whole':>8}" + "".join(f"{b:>18}" for b in BLOCKS) + f"{'framework':>11}")
    for name in names:
        r = bench(name, repeat)
        blocks = r["blocks_us"]
        framework = r["whole_us"] - sum(v for v in blocks.values() if v is not None)
        cells = "".join(f"{'-' if v is None else f'{v:.1f}':>18}" for v in blocks.values())
        print(f"{name:<34}{r['joints']:>7}{r['consequents']:>7}{r['wall']:>10.2f}{r['rtf']:>7.1f}{r['steps']:>8}"
              f"{r['evaluations']:>8}{r['whole_us']:>8.1f}{cells}{framework:>11.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
