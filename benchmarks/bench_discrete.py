"""The discrete plant against the continuous one: wall time and tracking of the same loop, in one run.

Run: .venv/bin/python benchmarks/bench_discrete.py [--repeat N] [--arms [--set FIELD=VALUE ...]]   (best of N, default 3)

For paper-output-feedback and ur5-output-feedback (16 s each): the continuous loop, the controller sampled at
1 kHz on the continuous plant, and the whole loop discrete at 1 kHz (lagged and sap). With --arms, the
generic preset on the arms of the docs' arms table in the discrete form (one run each). Prints the wall times
and their ratios to the continuous run: machines here are shared, so compare the ratios of one run.
"""

import argparse

from bench_closed_loop import best_run

from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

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
            m = run.metrics
            base = base or m["wall_time_s"]
            print(f"  {form:<28} {m['wall_time_s']:7.2f} s ({m['wall_time_s'] / base:4.2f} x continuous), "
                  f"worst steady RMS {max(m['steady_rms_error']):.3g} rad, status {m['status']}")
    if args.arms:
        print("arm-output-feedback, discrete at 1 kHz (lagged), one run each:")
        for name, plant in ARMS.items():
            m = simulate(load_scenario("arm-output-feedback", [f"plant={plant}", *FORMS["discrete (lagged)"],
                                                               *args.set])).metrics
            print(f"  {name:<6} worst steady RMS {max(m['steady_rms_error']):.3g} rad, real-time factor "
                  f"{m['real_time_factor']:.2f}, status {m['status']}, {len(m['warnings'])} warning(s)")


if __name__ == "__main__":
    main()
