"""What makes the fuzzy controller chatter, measured at the control tick (docs: smooth torque, issue 33).

Each row is one run of a preset with a few ``--set`` overrides, logged at every tick (``log_period`` = the
controller's period, 1 ms unless the row changes it). From the torque the plant receives, over t >= steady_start:

- chatter share per joint: x = tau_j minus its mean, X = rfft(x); the share of sum |X_k|^2 over f_k > 20 Hz
  in the sum over f_k > 0 (every shipped task lives below 2 Hz);
- the largest torque rate [N m/s] = max |diff tau_j| / tick; the total variation per second = sum |diff tau_j| /
  window.

Groups (``--only``): ``cause`` (each candidate alone, then together, on the Panda and the UR5 under the generic
preset and on the 2-DOF tuned preset, short runs), ``front`` (the generic preset's gains on every arm of the arms
table, the tracking against the smoothness), ``shipped`` (the shipped presets as they are, full runs),
``smooth-task`` (the Panda on a smooth task). Each writes docs/results/chatter/GROUP.{csv,json,md}:

    PYTHONPATH=. .venv/bin/python docs/chatter_study.py [--only GROUP ...] [--workers 2]
"""

import argparse
import csv
import json
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

OUT = Path(__file__).parent / "results" / "chatter"
CUTOFF = 20.0  # [Hz]
WALL_BUDGET = 150.0  # [s] a row that takes longer reads "timeout" (the continuous Panda: a stiff joint's tiny steps)
CHATTER_SHARE = 0.05  # [-] the target: at most this share of the torque's power above the cut-off, every joint
SHORT = ["duration=8.0", "steady_start=4.0"]  # two periods of a 4 s square wave would change the task; these are
# the preset's own 8 s period, its first half-period left out of the window

ARMS = {  # the arms table's arms (docs: arms)
    "Panda": "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}",
    "xArm7": "plant=!UrdfArm {file: xarm_description/urdf/xarm7.urdf}",
    "Z1": "plant=!UrdfArm {file: z1_description/urdf/z1.urdf}",
    "SO-100": "plant=!UrdfArm {file: so_arm_description/urdf/so100.urdf}",
    "UR3": "plant=!LibraryRobot {name: ur3}",
    "UR5": "plant=!LibraryRobot {name: ur5}",
    "UR10": "plant=!LibraryRobot {name: ur10}",
    "three-link": "plant=!UrdfArm {file: examples/three_link_arm.urdf}",
}

# The candidates, each alone, then together (the generic preset's values first: Gd 1e8, Gs 3e5, Q 1000, eps0
# 0.002, eps 0.001; the tuned 2-DOF preset's: Gd 4.93e7, Gs 8.87e5, Q 117, eps0 0.00133, eps 0.00199).
CANDIDATES = {
    "as shipped": [],
    "Gd / 100": ["controller.fuzzy.gamma=__GD100__"],
    "Gs / 100": ["controller.robust.gamma=__GS100__"],
    "Q position weight 30": ["controller.gains.Q=__Q30__"],
    "eps0 x 10": ["controller.robust.eps0=__EPS0X10__"],
    "eps0 x 100": ["controller.robust.eps0=__EPS0X100__"],
    "observer eps 0.005": ["observer.eps=0.005"],
    "budget / 2": ["controller.fuzzy.lo=__LO2__", "controller.fuzzy.hi=__HI2__"],
    "torque filter T = 5 ms": ["torque_filter.time_constant=0.005"],
    "torque filter T = 20 ms": ["torque_filter.time_constant=0.02"],
    "tick 0.5 ms (controller and plant)": ["sampling.period=0.0005", "log_period=0.0005"],
    "continuous plant, 1 ms controller": ["sampling.plant=continuous"],
    "continuous controller and plant": ["sampling.period=0.0", "sampling.plant=continuous"],
    "Gd / 100 and Q 30": ["controller.fuzzy.gamma=__GD100__", "controller.gains.Q=__Q30__"],
    "Gd / 100, Q 30, eps0 x 10": ["controller.fuzzy.gamma=__GD100__", "controller.gains.Q=__Q30__",
                                  "controller.robust.eps0=__EPS0X10__"],
}
CAUSE_BASES = {  # name -> (preset, overrides, values the placeholders take)
    "Panda, arm-output-feedback": ("arm-output-feedback", [ARMS["Panda"]],
                                   {"GD": 1e8, "GS": 3e5, "Q": None, "EPS0": 0.002, "LO": -95.0, "HI": 95.0}),
    "UR5, arm-output-feedback": ("arm-output-feedback", [ARMS["UR5"]],
                                 {"GD": 1e8, "GS": 3e5, "Q": None, "EPS0": 0.002, "LO": -95.0, "HI": 95.0}),
    "2-DOF, tuned-output-feedback": ("tuned-output-feedback", [],
                                     {"GD": 4.93e7, "GS": 8.87e5, "Q": 2, "EPS0": 0.00133, "LO": -145.0, "HI": 145.0}),
}


def _fill(overrides: list[str], v: dict) -> list[str]:
    q30 = "[30.0, 1.0]" if v["Q"] is None else "[30.0, 30.0, 1.0, 1.0]"
    words = {"__GD100__": f"{v['GD'] / 100:g}", "__GS100__": f"{v['GS'] / 100:g}", "__Q30__": q30,
             "__EPS0X10__": f"{v['EPS0'] * 10:g}", "__EPS0X100__": f"{v['EPS0'] * 100:g}",
             "__LO2__": f"{v['LO'] / 2:g}", "__HI2__": f"{v['HI'] / 2:g}"}
    out = []
    for word in overrides:
        for key, value in words.items():
            word = word.replace(key, value)
        out.append(word)
    return out


def cause_rows() -> list[dict]:
    rows = []
    for base, (preset, plant, values) in CAUSE_BASES.items():
        for case, overrides in CANDIDATES.items():
            rows.append({"base": base, "case": case, "preset": preset, "set": [*plant, *SHORT, *_fill(overrides, values)]})
    return rows


# The generic preset's gains on every arm (the front: tracking against smoothness). Each row of GAINS is one
# setting of (Gd, Gs, Q's position weight, eps0, observer eps), full runs.
FRONT_GAINS = {
    "shipped before (Gd 1e8, Q 1000, eps0 0.002, eps 0.001)": [],
}


def front_rows() -> list[dict]:
    return [{"base": arm, "case": case, "preset": "arm-output-feedback", "set": [plant, *overrides]}
            for case, overrides in FRONT_GAINS.items() for arm, plant in ARMS.items()]


def shipped_rows() -> list[dict]:
    rows = [{"base": arm, "case": "arm-output-feedback", "preset": "arm-output-feedback", "set": [plant]}
            for arm, plant in ARMS.items()]
    conditions = {"nominal": [], "encoder 4096 counts/rev": ["encoder.counts_per_rev=4096"],
                  "noise 1e-3 rad": ["encoder.noise_std=0.001", "encoder.seed=1"],
                  "delay 1 ms": ["encoder.delay_samples=1", "encoder.sample_period=0.001"]}
    for preset in ("tuned-output-feedback", "tuned-state-feedback"):
        rows += [{"base": "2-DOF", "case": f"{preset}, {name}", "preset": preset, "set": overrides}
                 for name, overrides in conditions.items()]
    rows.append({"base": "2-DOF", "case": "tuned-nominal-output-feedback", "preset": "tuned-nominal-output-feedback",
                 "set": []})
    return rows


GROUPS = {"cause": cause_rows, "front": front_rows, "shipped": shipped_rows}


def smoothness(t: np.ndarray, tau: np.ndarray, steady_start: float, tick: float) -> dict:
    """Per joint, over t >= steady_start: the share of power above CUTOFF, the largest rate, the TV per second."""
    window = t >= steady_start - 1e-12
    x = tau[window] - tau[window].mean(axis=0)
    power = np.abs(np.fft.rfft(x, axis=0)) ** 2
    f = np.fft.rfftfreq(x.shape[0], d=tick)
    total = power[f > 0].sum(axis=0)
    share = np.where(total > 0, power[f > CUTOFF].sum(axis=0) / np.where(total > 0, total, 1.0), 0.0)
    steps = np.abs(np.diff(tau[window], axis=0))
    length = float(t[window][-1] - t[window][0])
    return {"chatter_share": share.tolist(), "torque_rate": (steps.max(axis=0) / tick).tolist(),
            "torque_tv_per_s": (steps.sum(axis=0) / length).tolist()}


def run_row(row: dict) -> dict:
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation.run import simulate

    overrides = list(row["set"])
    scenario = load_scenario(row["preset"], overrides)
    tick = scenario.sampling.period or 0.001
    if not any(word.startswith("log_period=") for word in overrides):
        overrides.append(f"log_period={tick:g}")
    scenario = load_scenario(row["preset"], overrides)
    start = time.perf_counter()
    result = simulate(scenario, wall_budget=WALL_BUDGET)
    wall = time.perf_counter() - start
    a, m = result.arrays, result.metrics
    tau = a.get("tau_applied", a["tau"])
    limits = np.asarray(m["effort_limits"], dtype=float)
    peak = np.asarray(m["peak_applied_torque"], dtype=float)
    out = {**row, "status": m["status"], "wall_s": round(wall, 1),
           "steady_rms_error": m["steady_rms_error"], "time_at_bound": m["time_at_bound"],
           "peak_over_effort_limit": float(np.max(np.where(np.isfinite(limits), peak / limits, 0.0))),
           "tick": tick}
    out.update(smoothness(a["t"], tau, scenario.steady_start, scenario.log_period) if m["status"] == "ok" else {})
    return out


def _range(values, scale=1.0, digits=0) -> str:
    lo, hi = min(values) * scale, max(values) * scale
    return f"{lo:.{digits}f}" if f"{lo:.{digits}f}" == f"{hi:.{digits}f}" else f"{lo:.{digits}f} to {hi:.{digits}f}"


def markdown(rows: list[dict]) -> str:
    lines = [("| arm, preset | case | worst steady RMS [rad] | power above 20 Hz, per joint [%] | largest torque rate "
             "[N m/s] | TV [N m/s] | time at budget, worst joint [%] | peak / effort limit |"),
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] != "ok":
            lines.append(f"| {r['base']} | {r['case']} | {r['status']} | | | | | |")
            continue
        share = r["chatter_share"]
        mark = "" if max(share) <= CHATTER_SHARE else " **chatters**"
        bound = [b for b in r["time_at_bound"] if not math.isnan(b)]
        lines.append(f"| {r['base']} | {r['case']} | {max(r['steady_rms_error']):.4f} | {_range(share, 100)}{mark} | "
                     f"{max(r['torque_rate']):.3g} | {max(r['torque_tv_per_s']):.3g} | "
                     f"{100 * max(bound) if bound else 0:.0f} | {r['peak_over_effort_limit']:.2f} |")
    return "\n".join(lines) + "\n"


def write(group: str, rows: list[dict], command: str) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / f"{group}.json").write_text(json.dumps(rows, indent=1) + "\n")
    with open(OUT / f"{group}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["base", "case", "preset", "set", "status", "worst_steady_rms_error", "worst_chatter_share",
                    "least_chatter_share", "largest_torque_rate", "largest_torque_tv_per_s", "worst_time_at_bound",
                    "peak_over_effort_limit", "wall_s"])
        for r in rows:
            ok = r["status"] == "ok"
            bound = [b for b in r["time_at_bound"] if not math.isnan(b)]
            w.writerow([r["base"], r["case"], r["preset"], " ".join(r["set"]), r["status"],
                        max(r["steady_rms_error"]), max(r["chatter_share"]) if ok else "",
                        min(r["chatter_share"]) if ok else "", max(r["torque_rate"]) if ok else "",
                        max(r["torque_tv_per_s"]) if ok else "", max(bound) if bound else "",
                        r["peak_over_effort_limit"], r["wall_s"]])
    (OUT / f"{group}.md").write_text(markdown(rows) + f"\nMade by `{command}`.\n")


def _key(row: dict) -> str:
    return json.dumps([row["preset"], row["set"]])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", nargs="+", choices=sorted(GROUPS), default=sorted(GROUPS))
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    for group in args.only:
        rows = GROUPS[group]()
        start = time.perf_counter()
        cache_file = OUT / f".{group}-cache.json"  # rows already run (same preset and overrides): a rerun resumes
        cache = json.loads(cache_file.read_text()) if cache_file.exists() else {}
        todo = [r for r in rows if _key(r) not in cache]
        with ProcessPoolExecutor(args.workers) as pool:
            for future in as_completed([pool.submit(run_row, r) for r in todo]):
                r = future.result()
                cache[_key(r)] = r
                OUT.mkdir(parents=True, exist_ok=True)
                cache_file.write_text(json.dumps(cache))
                print(f"{r['base']} | {r['case']}: {r['status']}, rms {max(r['steady_rms_error']):.4g}, share "
                      f"{max(r.get('chatter_share', [float('nan')])):.3f}, rate "
                      f"{max(r.get('torque_rate', [float('nan')])):.4g} ({r['wall_s']} s)", flush=True)
        done = [{**cache[_key(r)], "base": r["base"], "case": r["case"]} for r in rows]
        command = f"python docs/chatter_study.py --only {group} --workers {args.workers}"
        write(group, done, command)
        print(f"{group}: {len(done)} runs in {time.perf_counter() - start:.0f} s on {os.cpu_count()} cores",
              file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
