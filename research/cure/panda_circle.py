"""The Panda's hand circle (examples/task_space.py's task, 16 s, steady from 4 s, a 1 ms log, held to libfranka's
1000 N m/s) under each settings row -> docs/results/cure/panda-circle.json (research/cure/table.py makes its table).

    PYTHONPATH=. .venv/bin/python research/cure/panda_circle.py && PYTHONPATH=. .venv/bin/python research/cure/table.py
"""

import json
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples"))
from task_space import PANDA, task_reference

from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

RESULTS = ROOT / "docs" / "results" / "cure"
CENTRE = ["controller.joint_scale.posture=centre", "controller.joint_scale.damping_frequency=20.0"]
CURE = ["controller.fuzzy.gamma=3.0e5", "controller.joint_scale.damping_frequency=100.0", "observer.eps=0.003"]
ROWS = (  # (settings, preset, its --set)
    # arm-output-feedback with issue 33's scale (K at the centre, damping at 20 rad/s), as it shipped when this ran
    ("arm-output-feedback", "arm-output-feedback", CENTRE),
    ("arm-output-feedback with the cure's three values", "arm-output-feedback", [*CENTRE, *CURE]),
    ("arm-output-feedback, K at the reference", "arm-output-feedback", ["controller.joint_scale.posture=reference",
                                                                        "controller.joint_scale.damping_frequency=20.0"]),
    ("arm-sines-output-feedback, the third round's (the cure's three values, K at the reference)",
     "arm-sines-output-feedback", ["controller.fuzzy.warm_start=false", "controller.robust.eps0=0.006",
                                   "controller.joint_scale.load_margin=1.5",
                                   "controller.joint_scale.damping_frequency=100.0", "controller.robust.theta_s0=0.0"]),
    (("arm-sines-output-feedback (and Theta from the model, eps0 8 ms, load margin 3, damping at 50 rad/s, theta_s "
      "from its bound)"),
     "arm-sines-output-feedback", []),
    ("arm-sines-output-feedback with eps0 6 ms (examples/task_space.py: ideal sensing)",
     "arm-sines-output-feedback", ["controller.robust.eps0=0.006"]),
)


def main() -> None:
    rows = []
    for settings, preset, sets in ROWS:
        scenario = load_scenario(preset, [f"plant={PANDA}", task_reference(), "duration=16", "steady_start=4",
                                          "log_period=0.001", "smoothness.rate_limit=[1000.0]", *sets])
        m = simulate(scenario).to_dict()
        rate = np.max(np.asarray(m["run_torque_rate"]) / np.asarray(m["torque_rate_limit"]))
        rows.append({"settings": settings, "preset": preset, "set": sets, "status": m["status"],
                     "frame_error_steady_rms": m["frame_error_steady_rms"],
                     "frame_error_steady_max": m["frame_error_steady_max"],
                     "steady_chatter": max(m["chatter_share"]), "run_chatter": max(m["run_chatter_share"]),
                     "rate_ratio": float(rate), "steady_rms": max(m["steady_rms_error"])})
        print(rows[-1], flush=True)
    data = {"task": "examples/task_space.py's hand circle on the Panda (1000 N m/s)", "rows": rows}
    (RESULTS / "panda-circle.json").write_text(json.dumps(data, indent=1) + "\n")


if __name__ == "__main__":
    main()
