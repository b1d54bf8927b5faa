"""Diagnose the default bench's failures of the second round: replay a few rows of
docs/results/cure/bench-centre/failures.txt (the preset before its scale followed the reference: each replay is given
``controller.joint_scale.posture=centre``) as they failed and with one candidate setting each, and tabulate what
metrics.json says per joint.

    PYTHONPATH=. .venv/bin/python research/cure/replays.py [--afofc .venv/bin/afofc] [--out /tmp/replays]
    # -> docs/results/cure/replays.md

Each row: the bench row, the --set added to its replay command, status, the worst joint's steady RMS, the worst
joint's whole-run chatter share and 99th-percentile torque rate over its limit, each joint's torque budget
(`joint_torque_bound` [N m]: the controller's clip, K_jj S_j) and peak commanded torque [N m].
"""

import argparse
import json
import pathlib
import re
import shlex
import subprocess

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
FAILURES = ROOT / "docs" / "results" / "cure" / "bench-centre" / "failures.txt"
CENTRE = ["--set", "controller.joint_scale.posture=centre"]  # the scale those failures ran with
OUT = ROOT / "docs" / "results" / "cure" / "replays.md"
BOX = ["controller.fuzzy.lo=-2000", "controller.fuzzy.hi=2000"]
REPLAYS = (  # (bench row, the candidate's --set)
    ("ur10/generic/ideal/payload/000", []),
    ("ur10/generic/ideal/payload/000", ["controller.fuzzy.lo=-400", "controller.fuzzy.hi=400"]),
    ("ur10/generic/ideal/payload/000", BOX),
    ("ur10/generic/ideal/payload/000", ["controller.joint_scale.load_margin=5.0"]),
    ("ur10/generic/ideal/payload/000", ["controller.robust.lo=-200", "controller.robust.hi=200"]),
    ("so100/generic/ideal/none/006", []),
    ("so100/generic/ideal/none/006", BOX),
    ("so100/generic/ideal/none/006", [*BOX, "controller.robust.eps0=0.02"]),
    ("so100/generic/ideal/none/006", ["controller.joint_scale.source=per_unit_inertia"]),
    ("panda/generic/ideal/none/016", []),
    ("panda/generic/ideal/none/016", ["controller.joint_scale.reference_inertia=10.0"]),
    ("panda/generic/ideal/none/016", ["controller.joint_scale.damping_frequency=5.0"]),
    ("panda/generic/ideal/none/016", ["controller.fuzzy.gamma=1e5"]),
    ("panda/generic/ideal/none/016", ["controller.joint_scale.source=per_unit_inverse_inertia"]),
)


def replay_command(row: str) -> list[str]:
    """The row's one-line replay (the line after its entry in failures.txt), without its --out."""
    lines = FAILURES.read_text().splitlines()
    index = next(i for i, line in enumerate(lines) if line.startswith(f"- `{row}`"))
    command = shlex.split(lines[index + 1].strip().strip("`"))
    cut = command.index("--out")
    return command[1:cut] + command[cut + 2:] + CENTRE  # without "afofc" and --out PATH


def fmt(values) -> str:
    return "[" + ", ".join(f"{v:.3g}" for v in values) + "]"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--afofc", default=str(ROOT / ".venv" / "bin" / "afofc"))
    parser.add_argument("--out", default="/tmp/replays")
    args = parser.parse_args()
    header = ("| bench row | --set | status | steady RMS [rad] | chatter | rate / limit | budget [N m] | peak torque "
              "[N m] |")
    rows = [header, "|---|---|---|---|---|---|---|---|"]
    for k, (row, sets) in enumerate(REPLAYS):
        folder = pathlib.Path(args.out) / f"{k:02d}-{re.sub('[^a-z0-9]+', '-', row)}"
        command = [args.afofc, *replay_command(row), *[x for s in sets for x in ("--set", s)], "--out", str(folder)]
        subprocess.run(command, check=False, capture_output=True)
        m = json.loads((folder / "metrics.json").read_text())
        rate = np.max(np.asarray(m["run_torque_rate"]) / np.asarray(m["torque_rate_limit"]))
        rows.append(f"| `{row}` | {', '.join(f'`{s}`' for s in sets) or 'as on the bench'} | {m['status']} | "
                    f"{max(m['steady_rms_error']):.3g} | {max(m['run_chatter_share']):.3g} | {rate:.3g} | "
                    f"{fmt(m['joint_torque_bound'])} | {fmt(m['peak_torque'])} |")
        print(rows[-1], flush=True)
    OUT.write_text("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
