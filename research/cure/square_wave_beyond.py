"""The generic square-wave preset one step away from its arms table (issue 43's first table, redone): its rows (the
Panda at its home, one tick late, at 2^17 counts a turn and both; the xArm7 one tick late), under the bench's encoder
set on every arm of the table, at four homes drawn in the middle half of each joint's range (the
Panda, the xArm7, the UR5, the Z1), with 0.15 % of the Panda's commands lost and the last one reused (six seeds), and
through the Panda's driver (`!Panda {}`), per settings row.

    PYTHONPATH=. python research/cure/square_wave_beyond.py [--jobs 2]

Writes docs/results/cure/square-wave-beyond.json (every run's figures); table.py renders square-wave-beyond.md.
Each settings row names its values explicitly, so that it reruns the same whatever the preset ships.
"""
import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # research/, for refresh_results and franka_study
from franka_study import BARE, ISSUE33, LATE_SHARE
from measure import SENSORS
from refresh_results import GENERIC_ARMS

OUT = Path(__file__).resolve().parents[2] / "docs" / "results" / "cure" / "square-wave-beyond.json"
SETTINGS = {  # name -> overrides of arm-output-feedback
    "issue 33's (K at the centre, damping at 20 rad/s)": ISSUE33,
    "K at the reference": ["controller.joint_scale.posture=reference",
                           "controller.joint_scale.damping_frequency=20.0"],
    "K at the reference, damping at 50 rad/s": ["controller.joint_scale.posture=reference",
                                                "controller.joint_scale.damping_frequency=50.0"],
}
ENCODER = SENSORS["encoder"]  # the bench's encoder set, as the cure's seeded set has it
HOME_ARMS, HOMES, HOME_SEED = ("panda", "xarm7", "ur5", "z1"), 4, 7
TOLERANCE, CHATTER = 0.01, 0.05  # [rad], [-]: the bench's targets (steady RMS; whole-run power above 20 Hz)


def homes(arm: str) -> list[list[str]]:
    """HOMES drawn homes of ``arm`` (the bench's draw_home, the middle half), each the square wave's offset, its
    amplitude 0.5 rad or less so that it stays 0.05 rad inside each limit."""
    from afofc_drake.models.plant_config import make_loop_plant
    from afofc_drake.scenario import load_scenario
    from afofc_drake.studies.bench.cases import arm_rng, draw_home

    plant = make_loop_plant(load_scenario("arm-output-feedback", [GENERIC_ARMS[arm]]).plant)
    lower, upper = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    rng, out = arm_rng(HOME_SEED, arm), []
    for _ in range(HOMES):
        home = draw_home(rng, lower, upper, 0.5)
        amplitude = np.clip(np.minimum(home - lower, upper - home) - 0.05, 0.05, 0.5)
        out.append([f"reference.offset={[round(float(x), 4) for x in home]}",
                    f"reference.amplitude={[round(float(x), 4) for x in amplitude]}"])
    return out


# Issue 43's first table, its rows of a sensor one step away (its drawn-home row is the home group)
ISSUE43 = [("panda", []), ("panda", ["encoder.delay_samples=1"]), ("xarm7", ["encoder.delay_samples=1"]),
           ("panda", ["encoder.counts_per_rev=131072"]), ("panda", ENCODER)]


def cases() -> list[dict]:
    out = [{"group": "issue 43's table", "arm": arm, "set": sets} for arm, sets in ISSUE43]
    out += [{"group": "encoder", "arm": arm, "set": ENCODER} for arm in GENERIC_ARMS]
    out += [{"group": "home", "arm": arm, "set": h} for arm in HOME_ARMS for h in homes(arm)]
    # as On a Franka's lost-command table: a !Panda with every other behaviour off, the last command reused
    out += [{"group": "lost commands", "arm": "panda", "set": ["driver=" + BARE.format(share=LATE_SHARE, seed=s)]}
            for s in range(1, 7)]
    out.append({"group": "!Panda {}", "arm": "panda", "set": ["driver=!Panda {}"]})
    return out


def run(job: tuple[str, dict]) -> dict:
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation import simulate

    settings, case = job
    outcome = simulate(load_scenario("arm-output-feedback", [GENERIC_ARMS[case["arm"]], *case["set"],
                                                             *SETTINGS[settings]]))
    m = outcome.metrics
    steady, chatter = m.worst("steady_rms_error"), m.worst("run_chatter_share")
    return {"settings": settings, **case, "status": outcome.status.value, "steady_rms": steady,
            "max_error": m.worst("max_error"), "run_chatter": chatter,
            "success": outcome.status.value == "ok" and steady <= TOLERANCE and chatter <= CHATTER}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=1)
    args = parser.parse_args()
    jobs = [(settings, case) for settings in SETTINGS for case in cases()]
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(run, jobs))
    OUT.write_text(json.dumps({"preset": "arm-output-feedback", "settings": SETTINGS, "rows": rows}, indent=1) + "\n")
    for settings in SETTINGS:
        mine = [r for r in rows if r["settings"] == settings]
        print(f"{settings}: {sum(r['success'] for r in mine)} of {len(mine)}")


if __name__ == "__main__":
    main()
