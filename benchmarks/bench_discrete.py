"""The discrete plant against the continuous one: wall time and tracking of the same loop, in one run.

Run: .venv/bin/python benchmarks/bench_discrete.py [--repeat N] [--arms [--set FIELD=VALUE ...]]   (best of N, default 3)

For paper-output-feedback and ur5-output-feedback (16 s each): the continuous loop, the controller sampled at
1 kHz on the continuous plant, and the whole loop discrete at 1 kHz (lagged and sap). With --arms, the
generic preset on the arms of the docs' arms table in the discrete form (one run each). Prints the wall times
and their ratios to the continuous run: machines here are shared, so compare the ratios of one run.

Two floors follow each preset's discrete rows, with the same discrete plant (lagged), the same 16 s and a logger at
the scenario's log period: the loop's own diagram with its two Python laws computing nothing (what the blocks
and the tick's events cost before any controller arithmetic), and the plant alone with two Python blocks that
compute nothing between its state and its torque (what any controller with two Python blocks costs at 1 kHz).
"""

import argparse
import time

import numpy as np
from bench_closed_loop import _Idle, best_run
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, LogVectorOutput

from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.models.plant_config import make_loop_plant
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import make_simulator, simulate
from afofc_drake.systems import fuzzy_law, robust_law

FORMS = {
    "continuous": [],
    "sampled, continuous plant": ["sampling.period=0.001"],
    "discrete (lagged)": ["sampling.period=0.001", "sampling.plant=discrete"],
    "discrete (sap)": ["sampling.period=0.001", "sampling.plant=discrete", "sampling.discrete_approximation=sap"],
}
ARMS = {"ur3": "!LibraryRobot {name: ur3}", "ur5": "!LibraryRobot {name: ur5}", "ur10": "!LibraryRobot {name: ur10}",
        "panda": "!UrdfArm {file: panda_description/urdf/panda.urdf}",
        "xarm7": "!UrdfArm {file: xarm_description/urdf/xarm7.urdf}",
        "z1": "!UrdfArm {file: z1_description/urdf/z1.urdf}",
        "so100": "!UrdfArm {file: so_arm_description/urdf/so100.urdf}"}


def _timed(simulator: Simulator, duration: float) -> float:
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(duration)
    return time.perf_counter() - start


def loop_without_arithmetic(preset: str, repeat: int) -> float:
    """[s] best wall time of the preset's discrete loop (lagged) with both laws' outputs zero and uncomputed."""
    scenario = load_scenario(preset, FORMS["discrete (lagged)"])
    calcs = fuzzy_law.FuzzyLaw._calc, robust_law.RobustLaw._calc
    zero = lambda self, context, output: output.SetFromVector(np.zeros(output.size()))
    fuzzy_law.FuzzyLaw._calc = robust_law.RobustLaw._calc = zero
    try:
        walls = []
        for _ in range(repeat):
            loop = make_closed_loop_diagram(scenario)
            walls.append(_timed(make_simulator(loop, scenario), scenario.duration))
    finally:
        fuzzy_law.FuzzyLaw._calc, robust_law.RobustLaw._calc = calcs
    return min(walls)


def plant_with_two_python_blocks(preset: str, repeat: int) -> float:
    """[s] best wall time of the preset's plant, discrete (lagged), driven by two Python blocks that compute nothing."""
    scenario = load_scenario(preset)
    walls = []
    for _ in range(repeat):
        builder = DiagramBuilder()
        plant = builder.AddSystem(make_loop_plant(scenario.plant, 0.001, "lagged"))
        n = plant.num_velocities()
        total = builder.AddSystem(Adder(2, n))
        for i in range(2):
            block = builder.AddSystem(_Idle(0, 2 * n, n))  # no state: a callback that reads u, outputs zeros
            builder.Connect(plant.get_state_output_port(), block.get_input_port())
            builder.Connect(block.get_output_port(), total.get_input_port(i))
        builder.Connect(total.get_output_port(), plant.get_actuation_input_port())
        LogVectorOutput(plant.get_state_output_port(), builder, publish_period=scenario.log_period)
        walls.append(_timed(Simulator(builder.Build()), scenario.duration))
    return min(walls)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--arms", action="store_true")
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                        help="an override for the arms' runs, e.g. controller.joint_scale.effort_margin=0.1")
    args = parser.parse_args()
    for preset in ("paper-output-feedback", "ur5-output-feedback"):
        print(f"{preset}:")
        base = None
        for form, overrides in FORMS.items():
            run = best_run(preset, args.repeat, overrides)
            m = run.to_dict()
            base = base or m["wall_time_s"]
            print(f"  {form:<28} {m['wall_time_s']:7.2f} s ({m['wall_time_s'] / base:4.2f} x continuous), "
                  f"worst steady RMS {max(m['steady_rms_error']):.3g} rad, status {m['status']}")
        for floor, timed in (("floor: laws computing nothing", loop_without_arithmetic),
                             ("floor: plant + 2 Python blocks", plant_with_two_python_blocks)):
            wall = timed(preset, args.repeat)
            print(f"  {floor:<28} {wall:7.2f} s ({wall / base:4.2f} x continuous)")
    if args.arms:
        print("arm-output-feedback, discrete at 1 kHz (lagged), one run each:")
        for name, plant in ARMS.items():
            m = simulate(load_scenario("arm-output-feedback", [f"plant={plant}", *FORMS["discrete (lagged)"],
                                                               *args.set])).to_dict()
            print(f"  {name:<6} worst steady RMS {max(m['steady_rms_error']):.3g} rad, real-time factor "
                  f"{m['real_time_factor']:.2f}, status {m['status']}, {len(m['warnings'])} warning(s)")


if __name__ == "__main__":
    main()
