"""An arm from a URDF file: the generic preset on examples/three_link_arm.urdf, which no preset was tuned for.

    .venv/bin/python examples/urdf_arm.py [--duration 16] [--out results/three-link-arm]

The file has no transmissions (actuators are added, with its effort limits) and a prismatic finger (fixed at
0). ``arm-output-feedback`` gives one value per per-joint field; the home posture comes from the arm.
"""

import argparse
from pathlib import Path

from afofc_drake.models import UrdfArm, load_urdf_arm
from afofc_drake.models.crosscheck import check_model
from afofc_drake.pages import save_run_with_pages
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

ARM = Path(__file__).with_name("three_link_arm.urdf")


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=16.0)
    parser.add_argument("--out", help="also save the run folder (data, figures, report, replay) here")
    args = parser.parse_args(argv)
    report = check_model(load_urdf_arm(UrdfArm(file=str(ARM))), samples=20)  # Drake against Pinocchio
    print(f"model check, Drake against Pinocchio: {'PASS' if report.ok else 'FAIL'}")
    scenario = load_scenario("arm-output-feedback", [f"plant=!UrdfArm {{file: {ARM}}}", f"duration={args.duration}",
                                                     f"steady_start={args.duration / 2}"])
    print(f"{scenario.num_joints} joints, home {scenario.reference.offset} rad")
    result = simulate(scenario)
    m = result.to_dict()
    print(f"status {m['status']}, steady RMS error per joint {', '.join(f'{v:.2g}' for v in m['steady_rms_error'])} "
          f"rad, peak torque {', '.join(f'{v:.2g}' for v in m['peak_applied_torque'])} N m "
          f"(effort limits {', '.join(f'{v:g}' for v in m['effort_limits'])})")
    if args.out:
        print(f"wrote {save_run_with_pages(result, args.out)}/")
    return m


if __name__ == "__main__":
    main()
