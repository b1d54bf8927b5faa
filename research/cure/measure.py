"""Issue 43 item 3: a fixed, seeded generalisation set for the generic preset, and candidate overrides.

Arms Panda, xArm7, UR5, Z1; 4 homes each drawn uniformly in the middle half of each joint range (seed 43); home 0 and 2
carry a two-component !Sines (phase pi/2, starting at rest at the home), homes 1 and 3 a minimum-jerk !Waypoints move
from the home and back; sensor sets: ideal, encoder 2^17 counts read one tick late, a 1.5 kg payload at 4 s.
A run is a success when it finished, its worst steady RMS <= 0.01 rad, and on every joint over the whole run its
torque power above 20 Hz <= 5 % and its 99th-percentile torque rate <= the joint's limit.

    PYTHONPATH=. python research/cure/measure.py --candidate NAME [--issue33] [--set k=v ...] \
        --out docs/results/cure/NAME.json [--sensors ideal,...]

(PYTHONPATH names the tree: python puts the script's folder, not the current one, first on sys.path.)
"""

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

PRESET = "arm-output-feedback"
ARMS = {
    "panda": ["plant=!UrdfArm {file: panda_description/urdf/panda.urdf}", "smoothness.rate_limit=[1000.0]"],
    "xarm7": ["plant=!UrdfArm {file: xarm_description/urdf/xarm7.urdf}"],
    "ur5": ["plant=!LibraryRobot {name: ur5}"],
    "z1": ["plant=!UrdfArm {file: z1_description/urdf/z1.urdf}"],
}
SENSORS = {
    "ideal": [],
    "encoder": ["encoder.counts_per_rev=131072", "encoder.delay_samples=1"],
    "payload": ["payload.mass=1.5", "payload.at_time=4.0"],
}
HOMES = 4
SEED = 43
COMMON = ["log_period=0.001", "duration=16.0", "steady_start=8.0"]
# arm-output-feedback's values (issue 33's, as on main at 22f1f5f and on this tree until the square wave took K at the
# reference): every candidate's --set is relative to them; --issue33 gives them explicitly first (with --preset
# arm-sines-output-feedback: issue 33's values on the multi-sine preset, the cure taken back). The rows made without
# it ran on the preset of then, whose scale was read at the centre: today the same rows need --issue33.
ISSUE33 = ["controller.fuzzy.gamma=3.0e6", "controller.joint_scale.damping_frequency=20.0", "observer.eps=0.001",
           "controller.joint_scale.posture=centre"]


def _fmt(v):
    return "[" + ", ".join(f"{x:.6f}" for x in v) + "]"


def homes_of(arm: str) -> np.ndarray:
    from afofc_drake.models.inverse_kinematics import arm_limits
    from afofc_drake.models.plant_config import make_loop_plant
    from afofc_drake.scenario import load_scenario
    scenario = load_scenario(PRESET, ARMS[arm])
    lower, upper, _ = arm_limits(make_loop_plant(scenario.plant))
    lower, upper = np.maximum(lower, -np.pi), np.minimum(upper, np.pi)  # an unlimited joint: one turn
    mid, half = (lower + upper) / 2, (upper - lower) / 4  # the middle half: mid +- a quarter of the range
    rng = np.random.default_rng([SEED, sorted(ARMS).index(arm)])
    return mid + half * rng.uniform(-1, 1, size=(HOMES, lower.size)), half


def task_of(arm: str, k: int) -> str:
    homes, half = homes_of(arm)
    home = homes[k]
    rng = np.random.default_rng([SEED, sorted(ARMS).index(arm), k, 1])
    n = home.size
    if k % 2 == 0:  # two sines, a cosine each (phase pi/2): at rest at offset + sum A = home at t = 0
        a1, a2 = 0.15 * rng.uniform(0.5, 1, n), 0.05 * rng.uniform(0.5, 1, n)
        a1, a2 = np.minimum(a1, half / 2), np.minimum(a2, half / 4)
        offset = home - a1 - a2
        return (f"reference=!Sines {{offset: {_fmt(offset)}, components: ["
                f"{{amplitude: {_fmt(a1)}, frequency: 0.2, phase: [1.5707963267948966]}}, "
                f"{{amplitude: {_fmt(a2)}, frequency: 0.5, phase: [1.5707963267948966]}}]}}")
    d1 = np.minimum(0.4, half) * rng.uniform(-1, 1, n)
    d2 = np.minimum(0.4, half) * rng.uniform(-1, 1, n)
    knots = [home, home + d1, home, home + d2, home, home]
    return ("reference=!Waypoints {t: [0.0, 3.0, 6.0, 9.0, 12.0, 16.0], shape: minimum_jerk, q: ["
            + ", ".join(_fmt(q) for q in knots) + "]}")


def cases():
    return [(arm, k, sensor) for sensor in SENSORS for arm in ARMS for k in range(HOMES)]


def run_case(args):
    (arm, k, sensor), extra, preset = args
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation import simulate
    overrides = ARMS[arm] + COMMON + [task_of(arm, k)] + SENSORS[sensor] + list(extra)
    start = time.time()
    row = {"arm": arm, "home": k, "sensor": sensor, "task": "sines" if k % 2 == 0 else "waypoints"}
    try:
        result = simulate(load_scenario(preset, overrides))
    except Exception as error:  # noqa: BLE001 (a failure is a row)
        return {**row, "status": "error", "message": str(error)[:300], "success": False}
    m = result.metrics
    s = m.smoothness
    rms = max(m.steady_rms_error) if m.steady_rms_error else float("nan")
    ratio = [r / lim for r, lim in zip(s.run_torque_rate, s.torque_rate_limit)] if s else [float("nan")]
    chat = s.run_chatter_share if s else [float("nan")]
    status = getattr(result.status, "value", str(result.status))
    ok = status == "ok" and rms <= 0.01 and max(chat) <= 0.05 and max(ratio) <= 1.0
    return {**row, "status": status, "steady_rms": rms, "run_chatter": max(chat),
            "chatter_joint": int(np.argmax(chat)) + 1, "rate_ratio": max(ratio),
            "rate_joint": int(np.argmax(ratio)) + 1, "success": bool(ok), "wall": time.time() - start}


def summary(rows):
    out = {}
    for sensor in SENSORS:
        sub = [r for r in rows if r["sensor"] == sensor]
        if not sub:
            continue
        fin = [r for r in sub if r["status"] != "error"]
        out[sensor] = {"cases": len(sub), "success": sum(r["success"] for r in sub),
                       "tracking": sum(r["status"] == "ok" and r.get("steady_rms", 1) <= 0.01 for r in sub),
                       "rms_max": max((r["steady_rms"] for r in fin), default=None),
                       "chatter_min": min((r["run_chatter"] for r in fin), default=None),
                       "chatter_max": max((r["run_chatter"] for r in fin), default=None),
                       "rate_ratio_min": min((r["rate_ratio"] for r in fin), default=None),
                       "rate_ratio_max": max((r["rate_ratio"] for r in fin), default=None)}
    return out


def main(argv=None):
    p = argparse.ArgumentParser()
    p.add_argument("--candidate", required=True)
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--sensors", default=",".join(SENSORS))
    p.add_argument("--arms", default=",".join(ARMS))
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--out", required=True)
    p.add_argument("--preset", default=PRESET, help="the base preset (arm-sines-output-feedback: the shipped cure)")
    p.add_argument("--issue33", action="store_true", help="start from issue 33's preset values (ISSUE33)")
    a = p.parse_args(argv)
    a.set = (ISSUE33 if a.issue33 else []) + a.set
    todo = [c for c in cases() if c[2] in a.sensors.split(",") and c[0] in a.arms.split(",")]
    with ProcessPoolExecutor(a.workers) as pool:
        rows = []
        for row in pool.map(run_case, [(c, a.set, a.preset) for c in todo]):
            rows.append(row)
            print("row", json.dumps(row), flush=True)
    result = {"candidate": a.candidate, "preset": a.preset, "set": a.set, "seed": SEED, "rows": rows,
              "summary": summary(rows)}
    with open(a.out, "w") as f:
        json.dump(result, f, indent=1)
    for sensor, s in result["summary"].items():
        print(a.candidate, sensor, json.dumps(s))
    for r in rows:
        if not r["success"]:
            print("  fail", r["arm"], r["home"], r["sensor"], r["status"], {k: round(r[k], 4) for k in
                  ("steady_rms", "run_chatter", "rate_ratio") if k in r}, r.get("chatter_joint"), r.get("rate_joint"),
                  r.get("message", ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
