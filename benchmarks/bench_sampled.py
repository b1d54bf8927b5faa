"""The sampled-data controller: the cost of one controller tick and the real-time factor of 16 s runs.

Run: .venv/bin/python benchmarks/bench_sampled.py [--period H] [--repeat N]   (default H = 0.001 s, N = 3)
Tick cost: at the state a run reaches at t = 8 s, the periodic discrete update of the three
blocks (observer, fuzzy controller, robust term) plus the outputs the plant's torque needs
(tau_d, tau_s), each block alone with its inputs fixed to their values in the loop, the
state re-set before each tick, so the controller's law is computed afresh as at a real tick. Then the real-time factor of
the 16 s runs of paper-output-feedback and tuned-nominal-output-feedback sampled at H, with the
continuous runs beside them, and last the continuous paper-output-feedback against the scipy
version of the same loop at equal accuracy (as in bench_closed_loop.py), and the sampled run once
more with xi and the projections replaced by constants: a wrong controller, timed only to show what
the loop's structure costs without its heaviest maths. All in one run, best of --repeat N
(default 3); compare ratios.
"""

import sys
from unittest import mock

import numpy as np
from bench_closed_loop import best_run, scipy_equal_accuracy
from timing import isolated_context, per_call_us

from afofc_drake.laws import kernels
from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import make_simulator

BLOCKS = {"observer": [], "fuzzy_controller": ["tau_d"], "robust_term": ["tau_s"]}


def tick_cost(name: str, period: float) -> dict:
    scenario = load_scenario(name, [f"sampling.period={period}"])
    loop = make_closed_loop_diagram(scenario)
    simulator = make_simulator(loop, scenario)
    simulator.Initialize()
    simulator.AdvanceTo(scenario.steady_start)
    root = simulator.get_context()
    costs = {}
    for block, outputs in BLOCKS.items():
        system = loop.subsystem(block)
        alone = isolated_context(system, root)
        state = alone.get_discrete_state_vector().CopyToVector()

        def one_tick(system=system, alone=alone, state=state, outputs=outputs):
            alone.SetDiscreteState(state)  # invalidates the outputs' caches
            system.EvalUniquePeriodicDiscreteUpdate(alone)
            for port in outputs:
                system.GetOutputPort(port).Eval(alone)

        costs[block] = per_call_us(one_tick)
    return costs


def without_the_heavy_maths(name: str, period: float, repeat: int) -> float:
    """Best wall time [s] of the sampled run with xi and the projections replaced by constants (a wrong
    controller, kept only to time the rest): what the loop's structure costs, Python traffic included."""
    def fuzzy_law(self, x, theta, s, *_):
        return np.concatenate([np.zeros(s.size), theta])

    with mock.patch.object(kernels.CompiledBasis, "law", fuzzy_law), \
            mock.patch.object(kernels, "robust_pass", lambda theta_s, s, *_: np.append(np.zeros(s.size), theta_s)):
        return best_run(name, repeat, [f"sampling.period={period}"]).wall_time_s


def main(argv: list[str]) -> int:
    period = float(argv[argv.index("--period") + 1]) if "--period" in argv else 0.001
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
    print(f"controller tick at period {period * 1e3:g} ms (microseconds; the budget of 10 % is {period * 1e5:.0f} us)")
    for name in ("paper-output-feedback", "tuned-nominal-output-feedback"):
        costs = tick_cost(name, period)
        cells = "  ".join(f"{k} {v:6.1f}" for k, v in costs.items())
        print(f"  {name:<24} {cells}  all three {sum(costs.values()):6.1f} us "
              f"({sum(costs.values()) / (period * 1e6):.1%} of the period)")
    print(f"16 s runs (build excluded, best of {repeat}):")
    runs = {}
    for name in ("paper-output-feedback", "tuned-nominal-output-feedback"):
        for h in (0.0, period):
            runs[name, h] = best_run(name, repeat, [f"sampling.period={h}"])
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
    ticks = round(16.0 / period)
    wall = without_the_heavy_maths("paper-output-feedback", period, repeat)
    print(f"paper-output-feedback sampled, xi and the projections replaced by constants: wall {wall:.2f} s, "
          f"{wall / ticks * 1e6:.0f} us a tick, real-time factor {16.0 / wall:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
