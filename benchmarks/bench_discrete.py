"""The discrete plant against the continuous one: wall time and tracking of the same loop, in one run.

Run: .venv/bin/python benchmarks/bench_discrete.py [--repeat N] [--duration S] [--arms [--set FIELD=VALUE ...]]
(best of N, default 3; S default 16, the presets' own, a shorter S also halving steady_start)

For paper-output-feedback and ur5-output-feedback (16 s each): the continuous loop, the controller sampled at
1 kHz on the continuous plant, and the whole loop discrete at 1 kHz (lagged and sap). With --arms, the
generic preset on the arms of the docs' arms table in the discrete form (one run each). Prints the wall times
and their ratios to the continuous run: machines here are shared, so compare the ratios of one run.

Floors follow each preset's discrete rows, with the same discrete plant (lagged), the same duration and a logger at
the scenario's log period: the loop's own diagram with its controller computing nothing (the fused form's
``controller_law``, and ``FuzzyLaw`` and ``RobustLaw`` should ``controller.fused=false`` be given: what the blocks
and the tick's events cost before any controller arithmetic), and the plant alone with one, then two, Python blocks
that compute nothing between its state and its torque (what any controller with one Python block, as the fused
controller, or two, as the unfused one, costs at 1 kHz).
"""

import argparse
import time

import numpy as np
from bench_closed_loop import _Idle, best_run
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, LogVectorOutput

from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.models.plant_config import make_loop_plant
from afofc_drake.models.robots import gravity_at
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import make_simulator, simulate
from afofc_drake.systems import controller_law, fuzzy_law, observed_controller_law, robust_law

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


# the Python blocks of both forms (the fused one with the observer's step under output feedback)
LAWS = (controller_law.ControllerLaw, observed_controller_law.ObservedControllerLaw, fuzzy_law.FuzzyLaw,
        robust_law.RobustLaw)


def holding_torque(scenario) -> np.ndarray:
    """[N m] the torque that holds the scenario's plant at rest at its home posture (its gravity): the floors hold the
    arm there, since an arm that falls into its joint limits makes the discrete plant's step dearer than the loop's."""
    return gravity_at(make_loop_plant(scenario.plant, 0.0, "lagged"), scenario.home)


def loop_without_arithmetic(preset: str, repeat: int, overrides=(), form: str = "discrete (lagged)") -> float:
    """[s] best wall time of the preset's loop in ``form`` (a key of FORMS; ``overrides`` after its own, so that
    they win) with its controller's outputs constant and uncomputed: ``controller_law``'s (or
    ``ObservedControllerLaw``'s) the ``holding_torque`` and zeros (Theta, theta_s constant), or under
    ``controller.fused=false`` both laws' zeros."""
    scenario = load_scenario(preset, [*FORMS[form], *overrides])
    calcs = [law._calc for law in LAWS]
    hold = holding_torque(scenario)

    def zero(self, context, output):
        out = np.zeros(output.size())
        if isinstance(self, controller_law.ControllerLaw | observed_controller_law.ObservedControllerLaw):
            out[:hold.size] = hold
        output.SetFromVector(out)

    for law in LAWS:
        law._calc = zero
    try:
        walls = []
        for _ in range(repeat):
            loop = make_closed_loop_diagram(scenario)
            walls.append(_timed(make_simulator(loop, scenario), scenario.duration))
    finally:
        for law, calc in zip(LAWS, calcs, strict=True):
            law._calc = calc
    return min(walls)


def plant_with_python_blocks(preset: str, repeat: int, overrides=(), blocks: int = 2) -> float:
    """[s] best wall time of the preset's plant, discrete (lagged), from its home posture, driven by ``blocks`` Python
    blocks that compute nothing (two by default, as the unfused controller's two laws; one, as ``controller_law``)
    and the ``holding_torque``."""
    scenario = load_scenario(preset, list(overrides))
    walls = []
    for _ in range(repeat):
        builder = DiagramBuilder()
        plant = builder.AddSystem(make_loop_plant(scenario.plant, 0.001, "lagged"))
        n = plant.num_velocities()
        total = builder.AddSystem(Adder(blocks + 1, n))
        for i in range(blocks):
            block = builder.AddSystem(_Idle(0, 2 * n, n))  # no state: a callback that reads u, outputs zeros
            builder.Connect(plant.get_state_output_port(), block.get_input_port())
            builder.Connect(block.get_output_port(), total.get_input_port(i))
        builder.Connect(builder.AddSystem(ConstantVectorSource(holding_torque(scenario))).get_output_port(),
                        total.get_input_port(blocks))
        builder.Connect(total.get_output_port(), plant.get_actuation_input_port())
        LogVectorOutput(plant.get_state_output_port(), builder, publish_period=scenario.log_period)
        simulator = Simulator(builder.Build())
        plant.SetPositions(plant.GetMyMutableContextFromRoot(simulator.get_mutable_context()), scenario.home)
        walls.append(_timed(simulator, scenario.duration))
    return min(walls)


def plant_with_two_python_blocks(preset: str, repeat: int, overrides=()) -> float:
    """``plant_with_python_blocks`` with two (the floor bench_peers.py prints)."""
    return plant_with_python_blocks(preset, repeat, overrides, blocks=2)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--duration", type=float, default=16.0, help="[s] of each preset's runs (16: their own)")
    parser.add_argument("--arms", action="store_true")
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                        help="an override for the arms' runs, e.g. controller.joint_scale.effort_margin=0.1")
    args = parser.parse_args()
    short = [] if args.duration == 16.0 else [f"duration={args.duration}", f"steady_start={args.duration / 2}"]
    floors = {"floor: controller computing nothing": loop_without_arithmetic,
              "floor: plant + 1 Python block": lambda *a: plant_with_python_blocks(*a, blocks=1),
              "floor: plant + 2 Python blocks": plant_with_two_python_blocks}
    for preset in ("paper-output-feedback", "ur5-output-feedback"):
        print(f"{preset}:")
        base = None
        for form, overrides in FORMS.items():
            run = best_run(preset, args.repeat, [*short, *overrides])
            m = run.to_dict()
            base = base or m["wall_time_s"]
            print(f"  {form:<35} {m['wall_time_s']:7.2f} s ({m['wall_time_s'] / base:4.2f} x continuous), "
                  f"worst steady RMS {max(m['steady_rms_error']):.3g} rad, status {m['status']}", flush=True)
        for floor, timed in floors.items():
            wall = timed(preset, args.repeat, short)
            print(f"  {floor:<35} {wall:7.2f} s ({wall / base:4.2f} x continuous)", flush=True)
    if args.arms:
        print("arm-output-feedback, discrete at 1 kHz (lagged), one run each:")
        for name, plant in ARMS.items():
            m = simulate(load_scenario("arm-output-feedback", [f"plant={plant}", *FORMS["discrete (lagged)"],
                                                               *args.set])).to_dict()
            print(f"  {name:<6} worst steady RMS {max(m['steady_rms_error']):.3g} rad, real-time factor "
                  f"{m['real_time_factor']:.2f}, status {m['status']}, {len(m['warnings'])} warning(s)")


if __name__ == "__main__":
    main()
