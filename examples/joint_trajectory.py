"""A joint trajectory from a file: the UR5 on examples/ur5_pick_and_place.csv (as a planner or a robot's log would
give it), with the generic preset.

    .venv/bin/python examples/joint_trajectory.py [--duration 16] [--out results/ur5-pick-and-place]
    .venv/bin/python examples/joint_trajectory.py --write-csv   # regenerate the file

The file holds 50 Hz samples of a pick-and-place cycle about the UR5's upright working posture: over the pick
point, down, up, across 0.8 rad of the base joint to the place point, down, up and back; each move a minimum-jerk
move of 2 s, at rest between moves. Its columns are ``t`` and the UR5's joint names. ``reference:
!JointTrajectory {file: ...}`` resamples it through a C2 spline (so q_d' and q_d'' agree with q_d); the run
folder keeps a copy (reference.csv).
"""

import argparse
from pathlib import Path

import numpy as np

from afofc_drake.pages import save_run_with_pages
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

CSV = Path(__file__).with_name("ur5_pick_and_place.csv")
JOINTS = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
          "wrist_3_joint"]
OVER_PICK = np.array([-0.4, -1.3, 1.6, -1.87, -1.57, 0.0])  # [rad]
DOWN = np.array([0.0, 0.25, -0.2, -0.05, 0.0, 0.0])  # [rad] from over a point to at it
OVER_PLACE = OVER_PICK + np.array([0.8, 0.0, 0.0, 0.0, 0.0, 0.6])
KNOTS = [OVER_PICK, OVER_PICK + DOWN, OVER_PICK, OVER_PLACE, OVER_PLACE + DOWN, OVER_PLACE, OVER_PICK]
MOVE, REST, RATE = 2.0, 0.5, 50.0  # [s] each move, the rest after it; [Hz] the file's samples


def write_csv(path: Path = CSV) -> Path:
    """The cycle's samples at RATE: minimum-jerk moves between KNOTS, REST s at rest after each."""
    t = np.arange(0.0, (MOVE + REST) * (len(KNOTS) - 1) + 1e-9, 1.0 / RATE)
    q = np.empty((t.size, 6))
    for i, ti in enumerate(t):
        k, into = divmod(ti, MOVE + REST)
        k = min(int(k), len(KNOTS) - 2)
        s = min(into / MOVE, 1.0) if ti < (MOVE + REST) * (len(KNOTS) - 1) else 1.0
        q[i] = KNOTS[k] + (KNOTS[k + 1] - KNOTS[k]) * (10 * s**3 - 15 * s**4 + 6 * s**5)
    rows = "\n".join(",".join(f"{v:.6f}" for v in (ti, *qi)) for ti, qi in zip(t, q))
    path.write_text(",".join(["t", *JOINTS]) + "\n" + rows + "\n")
    return path


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=16.0)
    parser.add_argument("--out", help="also save the run folder (data, figures, report, replay) here")
    parser.add_argument("--write-csv", action="store_true", help="regenerate the CSV file and stop")
    args = parser.parse_args(argv)
    if args.write_csv:
        print(f"wrote {write_csv()}")
        return {}
    scenario = load_scenario("arm-output-feedback", ["plant=!LibraryRobot {name: ur5}",
                                                     f"reference=!JointTrajectory {{file: {CSV}}}",
                                                     f"duration={args.duration}", f"steady_start={args.duration / 2}"])
    result = simulate(scenario)
    m = result.to_dict()
    print(f"status {m['status']}, steady RMS error per joint {', '.join(f'{v:.2g}' for v in m['steady_rms_error'])} "
          f"rad, peak torque {', '.join(f'{v:.3g}' for v in m['peak_applied_torque'])} N m")
    if args.out:
        print(f"wrote {save_run_with_pages(result, args.out)}/")
    return m


if __name__ == "__main__":
    main()
