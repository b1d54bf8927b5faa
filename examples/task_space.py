"""A task in the task space: the Panda's hand draws a horizontal circle (radius 0.1 m, 0.2 Hz), the generic preset
for smooth tasks that start at rest (``arm-sines-output-feedback``'s controller) tracking the joint path that inverse
kinematics solved for it. The sensing is ideal, so the robust term's boundary layer is the narrower 6 ms: the preset's
8 ms is against an encoder read one tick late, whose counts chatter through 6 ms on the light wrists of the
generalisation bench's arms; on this circle 8 ms leaves the Panda's joint 1 at the edge of 5 % of its torque power
above 20 Hz (docs: the cure, the Panda's hand circle).

    .venv/bin/python examples/task_space.py [--duration 16] [--out results/panda-circle]

The circle's 161 points (one every 0.1 s over 16 s) lie in the plane z = 0.5 m about (0.4, 0, 0.5) m; the hand
speeds up along it over the first 2 s and slows to rest over the last 2 s (a minimum-jerk speed profile), so the
arm starts and ends at rest. ``reference: !TaskSpace`` solves each point to a joint knot (Drake's
InverseKinematics, seeded from the last knot, a posture cost toward the Panda's ready posture for its
redundant joint, the hand's orientation held) and tracks the C2 spline of the knots; the metrics add the hand's
position error against the circle over the steady window.
"""

import argparse

import numpy as np

from afofc_drake.pages import save_run_with_pages
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

PANDA = "!UrdfArm {file: panda_description/urdf/panda.urdf}"
READY = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]  # [rad] the Panda's ready posture
CENTRE, RADIUS, FREQUENCY = np.array([0.4, 0.0, 0.5]), 0.1, 0.2  # [m], [m], [Hz]
TASK, STEP, RAMP = 16.0, 0.1, 2.0  # [s] the task's duration, between points, speeding up and slowing down
EPS0 = 0.006  # [s] the robust term's boundary layer under ideal sensing (the preset's 8 ms: an encoder a tick late)


def circle(task: float = TASK, step: float = STEP, ramp: float = RAMP) -> tuple[np.ndarray, np.ndarray]:
    """(t (K) [s], points (K, 3) [m]): the angle advances at 2 pi FREQUENCY times a speed that rises from 0 to 1
    over ``ramp`` (10 s^3 - 15 s^4 + 6 s^5) and falls back to 0 over the last ``ramp``."""
    fine = np.linspace(0.0, task, 16001)
    rise = np.clip(fine / ramp, 0, 1)
    fall = np.clip((task - fine) / ramp, 0, 1)
    speed = np.minimum(10 * rise**3 - 15 * rise**4 + 6 * rise**5, 10 * fall**3 - 15 * fall**4 + 6 * fall**5)
    angle = 2 * np.pi * FREQUENCY * np.concatenate([[0.0], np.cumsum((speed[1:] + speed[:-1]) / 2 * np.diff(fine))])
    t = np.round(np.arange(0.0, task + step / 2, step), 9)
    theta = np.interp(t, fine, angle)
    points = CENTRE + RADIUS * np.column_stack([np.cos(theta), np.sin(theta), np.zeros_like(theta)])
    return t, points


def task_reference(frame: str = "panda_hand") -> str:
    """The ``--set`` value of the circle: ``reference=!TaskSpace {...}``."""
    t, points = circle()
    rows = ", ".join(f"[{x:.6f}, {y:.6f}, {z:.6f}]" for x, y, z in points)
    times = ", ".join(f"{v:g}" for v in t)
    return (f"reference=!TaskSpace {{frame: {frame}, points: [{rows}], t: [{times}], orientation: hold, "
            f"posture: {READY}}}")


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=16.0)
    parser.add_argument("--out", help="also save the run folder (data, figures, report, replay) here")
    args = parser.parse_args(argv)
    scenario = load_scenario("arm-sines-output-feedback", [
        f"plant={PANDA}", task_reference(), f"duration={args.duration}", f"steady_start={min(4.0, args.duration / 2)}",
        f"controller.robust.eps0={EPS0}"])
    result = simulate(scenario)
    m = result.to_dict()
    print(f"status {m['status']}, worst joint steady RMS {max(m['steady_rms_error']):.2g} rad; hand position error "
          f"RMS {m['frame_error_steady_rms'] * 1e3:.3g} mm, max {m['frame_error_steady_max'] * 1e3:.3g} mm (IK residual "
          f"max {m['ik_residual_max']:.2g} m)")
    if args.out:
        print(f"wrote {save_run_with_pages(result, args.out)}/")
    return m


if __name__ == "__main__":
    main()
