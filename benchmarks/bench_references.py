"""How long each reference variant takes to build, and what it costs the loop, on a 7-joint arm (the Panda).

Run: .venv/bin/python benchmarks/bench_references.py [--duration 4] [--repeat 2]
Per variant (the square wave, the multi-sine preset's sines, minimum-jerk waypoints, a CSV joint trajectory, and
the hand circle of examples/task_space.py: 16 s, 161 points, IK included), each over a 16 s task:
- build: the wall time from the scenario's text to the built loop, the first time in this process (the file
  read, the spline, the IK and the limit checks), the arm's own model and home search excluded (made once before);
- the loop's real-time factor over ``--duration`` s of simulated time (best of ``--repeat``), and its ratio to
  the square wave's measured in the same run, interleaved. Absolute seconds depend on the shared machine.
"""

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from afofc_drake.diagrams.references.common import loop_plant
from afofc_drake.loop.closed_loop import make_closed_loop_diagram
from afofc_drake.models.inverse_kinematics import arm_joint_names
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
import task_space

PANDA = "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}"
READY = np.array(task_space.READY)


def variants(folder: Path) -> dict[str, str]:
    """name -> the ``reference=`` override of a 16 s task about the Panda's ready posture."""
    t = np.arange(0.0, 16.0 + 1e-9, 0.01)
    q = READY + 0.15 * np.sin(2 * np.pi * 0.25 * t)[:, None] * (1 - np.cos(2 * np.pi * t / 16))[:, None] / 2
    names = arm_joint_names(loop_plant(load_scenario("arm-output-feedback", [PANDA]).plant))
    csv = folder / "panda.csv"
    csv.write_text(",".join(["t", *names]) + "\n" + "\n".join(",".join(f"{v:.6f}" for v in (ti, *qi))
                                                             for ti, qi in zip(t, q)) + "\n")
    knots = [READY, READY + 0.2, READY - 0.1, READY]
    offset = ", ".join(f"{v:g}" for v in READY)
    return {
        "square wave": f"reference=!SquareWave {{period: 8.0, amplitude: [0.5], offset: [{offset}], wn: 2.0}}",
        "sines": (f"reference=!Sines {{offset: [{offset}], components: [{{amplitude: [0.12], frequency: 0.25}}, "
                  "{amplitude: [0.05], frequency: 0.5}, {amplitude: [0.02], frequency: 1.0}]}"),
        "waypoints": (f"reference=!Waypoints {{q: [{', '.join(str(np.round(k, 4).tolist()) for k in knots)}], "
                      "t: [0, 4, 10, 16], shape: minimum_jerk}"),
        "joint trajectory (1601 rows)": f"reference=!JointTrajectory {{file: {csv}}}",
        "task space (161 points, IK)": task_space.task_reference(),
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=4.0)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--out", help="also write the table as markdown here (docs/results/tasks/bench.md)")
    args = parser.parse_args()
    load_scenario("arm-output-feedback", [PANDA])  # the arm's model and home, once
    with tempfile.TemporaryDirectory() as tmp:
        overrides = variants(Path(tmp))
        loops, builds = {}, {}
        for name, reference in overrides.items():
            start = time.perf_counter()
            scenario = load_scenario("arm-output-feedback", [PANDA, reference, "duration=16", "steady_start=8"])
            loops[name] = make_closed_loop_diagram(scenario)
            builds[name] = time.perf_counter() - start
        factors = {name: 0.0 for name in overrides}
        for _ in range(args.repeat):
            for name in overrides:  # interleaved, so that a busy moment of the machine hits every variant
                scenario = load_scenario("arm-output-feedback", [PANDA, overrides[name], f"duration={args.duration}",
                                                                 f"steady_start={args.duration / 2}"])
                result = simulate(scenario)
                factors[name] = max(factors[name], result.metrics.real_time_factor)
    print(f"{'reference':32s} {'build [s]':>10s} {'real-time factor':>17s} {'/ square wave':>14s}")
    for name in overrides:
        print(f"{name:32s} {builds[name]:10.3f} {factors[name]:17.3f} {factors[name] / factors['square wave']:14.3f}")
    if args.out:
        rows = ["| reference (Panda, 16 s task) | build [s] | real-time factor | / the square wave's |", "|---|---|---|---|"]
        rows += [f"| {name} | {builds[name]:.2f} | {factors[name]:.3f} | {factors[name] / factors['square wave']:.3f} |"
                 for name in overrides]
        command = f"python benchmarks/bench_references.py --duration {args.duration:g} --repeat {args.repeat}"
        Path(args.out).write_text("\n".join(rows) + f"\n\n(`{command}`, best of {args.repeat}, "
                                  f"{args.duration:g} s simulated per run)\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
