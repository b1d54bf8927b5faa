"""The sampled-data controller: the cost of one controller tick and the real-time factor of 16 s runs.

Run: .venv/bin/python benchmarks/bench_sampled.py [--period H] [--repeat N] [--duration S]
(default H = 0.001 s, N = 3, S = 16: the presets' own; a shorter S also halves steady_start)
Tick cost, in both forms of the fuzzy controller: at the state a run reaches at t = steady_start (8 s), each block of
the tick alone, with its inputs fixed to their values in the loop. Fused (the default): the observer's periodic
discrete update, ``controller_law``'s one output (the held torque, tau_d, tau_s and the next Theta and theta_s, one
compiled call; its inputs marked changed before each call, so it computes afresh as at a real tick), and the two
``ZeroOrderHold``s ``fuzzy_controller`` and ``robust_term`` sampling those next values. With
``controller.fused=false``: the observer, and the fuzzy controller and the robust term as Diagrams of their own
(their discrete update plus the output the plant's torque needs, tau_d or tau_s), the state re-set before each
tick (each block timed through its Python binding, so a C++ block's figure includes one such call). Then the
real-time factor of the runs of paper-output-feedback and tuned-nominal-output-feedback sampled at
H, with the continuous runs beside them (the default form), and last the continuous paper-output-feedback against
the scipy version of the same loop at equal accuracy (as in bench_closed_loop.py), and the sampled run once more
with its controller's outputs constant (bench_discrete.py's floor: the holding torque, Theta and theta_s zero): a
wrong controller, timed only to show what the loop's structure costs without its arithmetic. All in one run, best
of --repeat N (default 3); compare ratios.
"""

import sys

from bench_closed_loop import best_run, scipy_equal_accuracy
from bench_discrete import loop_without_arithmetic
from timing import inputs_changed, isolated_context, per_call_us

from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import make_simulator

FORMS = {"fused": "controller.fused=true", "blocks": "controller.fused=false"}
# Block -> the outputs a tick computes in Python (the rest are C++ views of the state); blocks not in a form are
# skipped (fused: no adaptive Diagrams; fused=false: no controller_law, and fuzzy_controller has tau_d).
BLOCKS = {"observer": [], "controller_law": ["torque_and_rates"], "fuzzy_controller": ["tau_d"],
          "robust_term": ["tau_s"]}


def tick_cost(name: str, period: float, overrides=()) -> dict:
    scenario = load_scenario(name, [*overrides, f"sampling.period={period}"])
    loop = make_closed_loop_diagram(scenario)
    simulator = make_simulator(loop, scenario)
    simulator.Initialize()
    simulator.AdvanceTo(scenario.steady_start)
    root = simulator.get_context()
    costs = {}
    for block, outputs in BLOCKS.items():
        if not loop.diagram.HasSubsystemNamed(block):
            continue
        system = loop.subsystem(block)
        alone = isolated_context(system, root)
        ports = [system.GetOutputPort(port) for port in outputs if system.HasOutputPort(port)]
        if system.num_discrete_state_groups():
            state = alone.get_discrete_state_vector().CopyToVector()

            def one_tick(system=system, alone=alone, state=state, ports=ports):
                alone.SetDiscreteState(state)  # invalidates the outputs' caches
                system.EvalUniquePeriodicDiscreteUpdate(alone)
                for port in ports:
                    port.Eval(alone)
        else:  # controller_law: no state of its own, its inputs marked changed
            changed = inputs_changed(system, alone)

            def one_tick(changed=changed, alone=alone, ports=ports):
                changed()
                for port in ports:
                    port.Eval(alone)

        costs[block] = per_call_us(one_tick)
    return costs


def controller_computing_nothing(name: str, repeat: int, overrides=()) -> float:
    """Best wall time [s] of the sampled run (``overrides`` set its period) with every Python law's output constant
    and uncomputed (bench_discrete's floor on the continuous plant: the holding torque, Theta and theta_s zero; a
    wrong controller, kept only to time the rest): what the loop's structure costs, Python traffic included."""
    return loop_without_arithmetic(name, repeat, overrides, form="sampled, continuous plant")


def main(argv: list[str]) -> int:
    period = float(argv[argv.index("--period") + 1]) if "--period" in argv else 0.001
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
    duration = float(argv[argv.index("--duration") + 1]) if "--duration" in argv else 16.0
    base = [] if duration == 16.0 else [f"duration={duration}", f"steady_start={duration / 2}"]
    print(f"controller tick at period {period * 1e3:g} ms (microseconds; the budget of 10 % is {period * 1e5:.0f} us)")
    for name in ("paper-output-feedback", "tuned-nominal-output-feedback"):
        for form, fused in FORMS.items():
            costs = tick_cost(name, period, [*base, fused])
            cells = "  ".join(f"{k} {v:6.1f}" for k, v in costs.items())
            print(f"  {name:<30} {form:<7} {cells}  the tick's blocks {sum(costs.values()):6.1f} us "
                  f"({sum(costs.values()) / (period * 1e6):.1%} of the period)", flush=True)
    print(f"{duration:g} s runs (build excluded, best of {repeat}):")
    runs = {}
    for name in ("paper-output-feedback", "tuned-nominal-output-feedback"):
        for h in (0.0, period):
            runs[name, h] = best_run(name, repeat, [*base, f"sampling.period={h}"])
            m = runs[name, h].to_dict()
            label = "continuous" if h == 0 else f"sampled {h * 1e3:g} ms"
            print(f"  {name:<24} {label:<16} wall {m['wall_time_s']:6.2f} s  real-time factor "
                  f"{m['real_time_factor']:5.1f}  steps {m['integrator']['num_steps_taken']:6d}  "
                  f"steady RMS {', '.join(f'{v:.3g}' for v in m['steady_rms_error'])} rad", flush=True)
    run = runs["paper-output-feedback", 0.0]
    drake_err, tol, err, wall, _ = scipy_equal_accuracy(run, repeat)
    print(f"continuous paper-output-feedback against scipy (RK45 at {tol:.0e}, error {err:.2e} <= Drake's "
          f"{drake_err:.2e}): scipy {wall:.3f} s, Drake {run.wall_time_s:.3f} s, "
          f"scipy/Drake {wall / run.wall_time_s:.2f}")
    ticks = round(duration / period)
    wall = controller_computing_nothing("paper-output-feedback", repeat, [*base, f"sampling.period={period}"])
    print(f"paper-output-feedback sampled, its controller computing nothing (the holding torque): wall {wall:.2f} s, "
          f"{wall / ticks * 1e6:.0f} us a tick, real-time factor {duration / wall:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
