"""Rewrite the result files the docs' tables are made from: ``afofc reproduce``, ``afofc compare``, the arm
presets, the generic preset on several arms and on the tasks of docs/tasks.md, the troubleshooting page's runs, then
copy their data files (not the pages) under docs/results/. Run it after a change that moves a figure:

    .venv/bin/python research/refresh_results.py [--workers N] [--only PART ...]

Run it from the repository's root (the sweeps' specs are read from specs/sweep/). The tunes (docs/results/tune/)
take longer and are rewritten by ``research/refresh_tunes.sh``.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from afofc_drake.pages.tables import COMMAND_FILE, WALL_FILE

DOCS_RESULTS = Path(__file__).resolve().parents[1] / "docs" / "results"
ARM_PRESETS = ("ur5-output-feedback", "double-pendulum-output-feedback")
# The generic preset on arms it was never tuned for: name -> the plant override.
GENERIC_ARMS = {
    "ur3": "plant=!LibraryRobot {name: ur3}",
    "ur5": "plant=!LibraryRobot {name: ur5}",
    "ur10": "plant=!LibraryRobot {name: ur10}",
    "xarm7": "plant=!UrdfArm {file: xarm_description/urdf/xarm7.urdf}",
    "panda": "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}",
    "z1": "plant=!UrdfArm {file: z1_description/urdf/z1.urdf}",
    "so100": "plant=!UrdfArm {file: so_arm_description/urdf/so100.urdf}",
    "three-link-example": "plant=!UrdfArm {file: examples/three_link_arm.urdf}",
}
FIGURES = {"compare/compare.png": "compare.png", "compare/payload_errors.png": "payload_errors.png",
           "reproduce/recovery/recovery.png": "recovery.png",
           "reproduce/runs/paper-output-feedback/tracking.png": "paper-output-feedback.png",
           "reproduce/runs/tuned-output-feedback/tracking.png": "tuned-output-feedback.png"}
READY = "[0, -0.785, 0, -2.356, 0, 1.571, 0.785]"  # [rad] the Panda's ready posture
PANDA, XARM7 = "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}", \
    "plant=!UrdfArm {file: xarm_description/urdf/xarm7.urdf}"
# The tasks page (docs: tasks): name -> the command's words after ``afofc`` (or after python, for an example).
TASKS = {
    "square-wave-ur5": ["run", "arm-output-feedback"],
    "sines-ur5": ["run", "arm-sines-output-feedback"],
    "sines-panda": ["run", "arm-sines-output-feedback", "--set", PANDA],
    "sines-panda-ready": ["run", "arm-sines-output-feedback", "--set", PANDA, "--set", f"reference.offset={READY}"],
    "sines-xarm7": ["run", "arm-sines-output-feedback", "--set", XARM7],
    "waypoints-panda": ["run", "arm-output-feedback", "--set", PANDA, "--set",
                        ("reference=!Waypoints {q: [[0, -0.785, 0, -2.356, 0, 1.571, 0.785], [0.5, -0.4, 0.3, -2.0, "
                         "0.2, 1.8, 0.9], [-0.4, -0.9, -0.2, -2.5, -0.2, 1.4, 0.6], [0, -0.785, 0, -2.356, 0, 1.571, "
                         "0.785]], t: [0, 4, 9, 14], shape: minimum_jerk}")],
    "ur5-pick-and-place": ["run", "arm-output-feedback", "--set", "plant=!LibraryRobot {name: ur5}", "--set",
                           "reference=!JointTrajectory {file: examples/ur5_pick_and_place.csv}"],
    "panda-circle": ["examples/task_space.py"],
}
# The troubleshooting page's runs (docs: troubleshooting): name -> the command's words after ``afofc``.
TROUBLE = {
    "tuned-under-noise": ["run", "tuned-output-feedback", "--set", "encoder.noise_std=0.001", "--set",
                          "encoder.seed=1"],
    "paper-lost": ["run", "paper-output-feedback", "--set", "lost_error=1"],
}
TASK_FIGURES = {"tasks/panda-circle/frame_path.png": "panda-circle.png"}
SWEEPS = ("specs/sweep/generic-gains.yaml", "specs/sweep/coupled-arms.yaml", "specs/sweep/coupled-rule-base.yaml",
          "specs/sweep/panda-home.yaml")  # the coupled-arm study (docs: arms)
KEPT = ("metrics.json", "scenario.yaml", "recovery.csv", "compare.csv", "compare.md", "sweep.csv", COMMAND_FILE,
        WALL_FILE, "reference.csv")


# What --only may name: the reproduction and the comparisons, the arm presets, the generic preset's arms, the sweeps,
# the tasks, the troubleshooting page's runs.
PARTS = ("studies", "arms", "generic", "sweeps", "tasks", "troubleshooting")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--workers", default="2")
    parser.add_argument("--only", nargs="+", choices=PARTS, default=list(PARTS),
                        help="rewrite these parts alone (default: all); the others' files are kept")
    args = parser.parse_args()
    afofc = [sys.executable, "-m", "afofc_drake.cli"]
    with tempfile.TemporaryDirectory() as tmp:
        # Each comparison as a user runs it: its default per-run budgets, from each controller's nominal run.
        studies = (["reproduce", "--out", f"{tmp}/reproduce"],
                   ["compare", "--out", f"{tmp}/compare"],
                   ["compare", "--base", "ur5-output-feedback", "--out", f"{tmp}/compare-ur5"])
        for command in studies if "studies" in args.only else ():
            start = time.perf_counter()
            subprocess.run([*afofc, *command, "--workers", args.workers], check=True)
            shown = " ".join(word if not word.startswith(tmp) else "F" for word in ["afofc", *command])
            (Path(command[command.index("--out") + 1]) / WALL_FILE).write_text(json.dumps(
                {"command": f"{shown} --workers {args.workers}", "wall_s": time.perf_counter() - start,
                 "workers": int(args.workers), "cores": os.cpu_count()}) + "\n")
        for preset in ARM_PRESETS if "arms" in args.only else ():
            subprocess.run([*afofc, "run", preset, "--out", f"{tmp}/arms/{preset}"], check=True)
        for name, plant in GENERIC_ARMS.items() if "generic" in args.only else ():
            out = Path(tmp) / "generic" / name
            # A run that fails is a row with its status (exit 1), not the end of the refresh.
            subprocess.run([*afofc, "run", "arm-output-feedback", "--set", plant, "--out", str(out)], check=False)
            (out / COMMAND_FILE).write_text(f"afofc run arm-output-feedback --set '{plant}' --out F\n")
        for spec in SWEEPS if "sweeps" in args.only else ():
            out = Path(tmp) / "sweeps" / Path(spec).stem
            subprocess.run([*afofc, "sweep", spec, "--out", str(out), "--workers", args.workers], check=True)
            (out / COMMAND_FILE).write_text(f"afofc sweep {spec} --out F --workers {args.workers}\n")
        for name, words in TASKS.items() if "tasks" in args.only else ():
            out = Path(tmp) / "tasks" / name
            example = words[0].endswith(".py")
            command = [sys.executable, *words] if example else [*afofc, *words]
            subprocess.run([*command, "--out", str(out)], check=False)  # a failed run is a row with its status
            shown = " ".join(f"'{w}'" if " " in w else w for w in (["python"] if example else ["afofc"]) + words)
            (out / COMMAND_FILE).write_text(f"{shown} --out F\n")
        for name, words in TROUBLE.items() if "troubleshooting" in args.only else ():
            out = Path(tmp) / "troubleshooting" / name
            subprocess.run([*afofc, *words, "--out", str(out)], check=False)  # the lost run exits 1, as it should
            shown = " ".join(f"'{w}'" if " " in w else w for w in ["afofc", *words])
            (out / COMMAND_FILE).write_text(f"{shown} --out F\n")
        # The folders this script makes, each run's alone: what other commands write beside them (tune/,
        # tasks/bench.md from bench_references.py) is kept.
        for written in Path(tmp).iterdir():
            grouped = written.name in ("arms", "generic", "sweeps", "tasks", "troubleshooting")
            for folder in written.iterdir() if grouped else [written]:
                shutil.rmtree(DOCS_RESULTS / folder.relative_to(tmp), ignore_errors=True)
        for path in Path(tmp).rglob("*"):
            if path.name in KEPT:
                target = DOCS_RESULTS / path.relative_to(tmp)
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(path, target)
        for source, name in FIGURES.items() if "studies" in args.only else ():  # the pages' figures, same runs
            shutil.copy2(Path(tmp) / source, DOCS_RESULTS.parent / name)
        for source, name in TASK_FIGURES.items() if "tasks" in args.only else ():
            shutil.copy2(Path(tmp) / source, DOCS_RESULTS.parent / name)
    print(f"wrote {DOCS_RESULTS}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
