"""Real-time factor of the arm presets, with the derivative evaluation cost split by block, in both forms of the
fuzzy controller.

Run: .venv/bin/python benchmarks/bench_arms.py [--repeat N] [--set FIELD=VALUE ...] [PRESET ...]
(default presets: ur5-output-feedback, double-pendulum-output-feedback)

For each preset, fused (the default: ``controller_law``, one Python block for both laws and the torque, Theta and
theta_s in the C++ Integrators ``fuzzy_controller`` and ``robust_term``) and with ``controller.fused=false`` (the
two adaptive blocks, each a Python law with its state, then ``torque_sum``, ``saturation`` ...): best-of-N wall
time of the Drake Simulator (build excluded), the real-time factor (simulated / wall), the integrator's steps and
derivative evaluations. Then, at the state reached at t = steady_start, the cost of one derivative evaluation:
the whole diagram, and each block alone (a context of its own, inputs fixed to their values in the loop, the
state re-set, or for a block with no state its inputs marked changed, before every call so that no cache is
reused): the plant (C++ MultibodyPlant), the reference, the observer and the fuzzy controller's blocks ("-": not
in this form), each timed through its Python binding, so a C++ block's figure includes one such call. "framework" is the whole minus the blocks: the diagram's plumbing (MatrixGains, Selectors,
Demultiplexers, state vectors). All in one run; compare ratios.
"""

import sys
import time

from timing import inputs_changed, isolated_context, per_call_us

from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import make_simulator

PRESETS = ["ur5-output-feedback", "double-pendulum-output-feedback"]
FORMS = {"fused": "controller.fused=true", "blocks": "controller.fused=false"}
# Block -> the output ports a derivative evaluation of the loop computes (Python callbacks; the state
# output ports x_desired, e_hat, theta, theta_s and the plant's state are C++ views of the state). A block's ports
# that its form does not have are left out: fused, fuzzy_controller and robust_term are Integrators (their state).
BLOCKS = {"plant": [], "reference": [], "observer": [], "controller_law": ["torque_and_rates"],
          "fuzzy_controller": ["tau_d"], "robust_term": ["tau_s"]}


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
    outputs = [system.GetOutputPort(port) for port in BLOCKS[name] if system.HasOutputPort(port)]
    changed = inputs_changed(system, alone) if x.size == 0 and system.num_input_ports() else lambda: None

    def evaluate():
        alone.SetContinuousState(x)
        changed()  # a block with no state (controller_law) computes afresh, as at each of the loop's evaluations
        system.CalcTimeDerivatives(alone, derivatives)
        for port in outputs:
            port.Eval(alone)

    return per_call_us(evaluate)


def bench(name: str, repeat: int, form: str, overrides=()) -> dict:
    scenario = load_scenario(name, [*overrides, FORMS[form]])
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
    best["consequents"] = loop.subsystem("theta_monitor").get_input_port().size()  # Theta, R n
    return best


def main(argv: list[str]) -> int:
    repeat = 3
    if "--repeat" in argv:
        i = argv.index("--repeat")
        repeat = int(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    overrides = []  # --set FIELD=VALUE, for every preset (e.g. a shorter duration and steady_start)
    while "--set" in argv:
        i = argv.index("--set")
        overrides.append(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    names = argv or PRESETS
    print(f"best of {repeat}; per-evaluation costs in microseconds")
    print(f"{'preset':<34}{'form':>7}{'joints':>7}{'Theta':>7}{'wall [s]':>10}{'RTF':>7}{'steps':>8}{'evals':>8}"
          f"{'whole':>8}" + "".join(f"{b:>18}" for b in BLOCKS) + f"{'framework':>11}")
    for name in names:
        for form in FORMS:
            r = bench(name, repeat, form, overrides)
            blocks = r["blocks_us"]
            framework = r["whole_us"] - sum(v for v in blocks.values() if v is not None)
            cells = "".join(f"{'-' if v is None else f'{v:.1f}':>18}" for v in blocks.values())
            print(f"{name:<34}{form:>7}{r['joints']:>7}{r['consequents']:>7}{r['wall']:>10.2f}{r['rtf']:>7.1f}{r['steps']:>8}"
                  f"{r['evaluations']:>8}{r['whole_us']:>8.1f}{cells}{framework:>11.1f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
