"""The Panda through its driver (docs: On a Franka; issue 44): the generic presets and the Panda presets, in process
through `driver: !Panda {}`, one in lock-step against its in-process run, and the start transient that tells why
the generic gains diverge under the rate limit; and each preset with a few commands lost (reused), as a realtime run
loses a few (``LATE``).

Run: .venv/bin/python research/franka_study.py [--jobs 2] [--late-only]   (--late-only: the LATE rows alone, into the
json's other figures as they are)
Writes docs/results/franka/measurements.json (every figure) and measurements.md (the page's tables, made from it).
"""

import argparse
import json
import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parents[1] / "docs" / "results" / "franka"
PANDA = "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}"
RUNS = {  # label -> (preset, overrides)
    "arm-output-feedback, no driver (!Direct)": ("arm-output-feedback", [PANDA]),
    "arm-output-feedback through !Panda {}": ("arm-output-feedback", [PANDA, "driver=!Panda {}"]),
    "arm-output-feedback through !Panda {torque_rate_limit: .inf}": (
        "arm-output-feedback", [PANDA, "driver=!Panda {torque_rate_limit: .inf}"]),
    # the driver adds g(q) itself, so the preset's warm start (Theta(0) holding gravity) is off: it would count twice
    "arm-sines-output-feedback through !Panda {}": ("arm-sines-output-feedback", [
        PANDA, "driver=!Panda {}", "controller.fuzzy.warm_start=false"]),
    "panda-output-feedback (through !Panda {})": ("panda-output-feedback", []),
    "panda-sines-output-feedback (through !Panda {})": ("panda-sines-output-feedback", []),
    # drake-franka-driver's torque mode filters at its own --low_pass_freq, 30 Hz by default, not libfranka's 100 Hz
    "panda-output-feedback through !Panda {low_pass_cutoff: 30} (drake-franka-driver's default)": (
        "panda-output-feedback", ["driver=!Panda {low_pass_cutoff: 30.0}"]),
    "panda-sines-output-feedback through !Panda {low_pass_cutoff: 30} (drake-franka-driver's default)": (
        "panda-sines-output-feedback", ["driver=!Panda {low_pass_cutoff: 30.0}"]),
}
LOCKSTEP = "panda-output-feedback (through !Panda {})"
# The first 4.5 s of panda-output-feedback (the square wave's first step at 4 s included), logged at every tick, at
# the generic preset's adaptation gains, a tenth of them, and the Panda preset's; through !Panda {} and without it.
# On issue 33's scale (read once at the offset, damping at 20 rad/s), the Panda presets' until the cure's seventh
# round reached them: the table as it was measured.
ISSUE33 = ["controller.joint_scale.posture=centre", "controller.joint_scale.damping_frequency=20.0"]
GENERIC = [*ISSUE33, "controller.fuzzy.gamma=3e6", "controller.robust.gamma=3e5"]
TENTH = [*ISSUE33, "controller.fuzzy.gamma=3e5", "controller.robust.gamma=3e4"]
START = {"Gd 3e6, robust gamma 3e5 (arm-output-feedback's), through !Panda {}": GENERIC,
         "Gd 3e6, robust gamma 3e5, no driver": [*GENERIC, "driver=!Direct {}"],
         "Gd 3e5, robust gamma 3e4, through !Panda {}": TENTH,
         "Gd 3e5, robust gamma 3e4, no driver": [*TENTH, "driver=!Direct {}"],
         "Gd 1e5, robust gamma 3e4 (panda-output-feedback), through !Panda {}": ISSUE33}
START_TIMES = (0.05, 0.1, 1.0, 3.9)
# A realtime run's few late commands (0.11 to 0.16 % of the ticks in docs/results/lcm/realtime-direct.md): the arm
# applies the last command again at such a tick, as libfranka reuses a lost one. In process, ``command_loss`` drops a
# seeded LATE_SHARE of the commands, the driver's lost-command policy reusing the last; without a driver, through a
# !Panda with every other behaviour off (seed 0, no loss: the !Direct run's numbers).
LATE_SHARE = 0.0015
LATE_SEEDS = range(1, 7)
BARE = ("!Panda {{torque_rate_limit: .inf, low_pass_cutoff: 0.0, gravity_compensation: false, lost_command_limit: 0, "
        "command_expiry: 0.0, command_loss: {{share: {share}, seed: {seed}}}}}")
THROUGH = "!Panda {{command_loss: {{share: {share}, seed: {seed}}}}}"
LATE = {  # label -> (preset, overrides, the driver with the loss)
    "arm-output-feedback, no driver": ("arm-output-feedback", [PANDA], BARE),
    "arm-sines-output-feedback, no driver": ("arm-sines-output-feedback", [PANDA], BARE),
    "panda-output-feedback (through !Panda {})": ("panda-output-feedback", [], THROUGH),
    "panda-sines-output-feedback (through !Panda {})": ("panda-sines-output-feedback", [], THROUGH),
}


def _run(label: str) -> dict:
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation import simulate

    preset, sets = RUNS[label]
    outcome = simulate(load_scenario(preset, sets))
    m = outcome.metrics
    driver = m.driver
    return {"label": label, "preset": preset, "overrides": sets, "status": outcome.status.value,
            "steady_rms_worst": m.worst("steady_rms_error"), "steady_rms": m.steady_rms_error,
            "run_torque_rate_p99_worst": m.worst("run_torque_rate"),
            "driver": None if driver is None else vars(driver)}


def _lockstep(label: str) -> dict:
    from afofc_drake.hardware.lcm_pair import run_lockstep_pair
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation import simulate

    preset, sets = RUNS[label]
    scenario = load_scenario(preset, sets)
    in_process = simulate(scenario)
    arm, _ = run_lockstep_pair(scenario)
    diffs = {name: float(np.max(np.abs(in_process.arrays[name] - arm.arrays[name])))
             for name in ("q", "v", "tau_applied")}
    return {"label": label, "status": arm.status.value, "steady_rms_worst": arm.metrics.worst("steady_rms_error"),
            "max_abs_diff": diffs, "bit_equal": all(d == 0 for d in diffs.values()),
            "driver_equal": arm.metrics.driver == in_process.metrics.driver,
            "driver": vars(arm.metrics.driver)}


def _start(label: str) -> dict:
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation import simulate

    sets = [*START[label], "duration=4.5", "steady_start=2.25", "log_period=0.001"]
    outcome = simulate(load_scenario("panda-output-feedback", sets))
    a = outcome.arrays
    t, tau = a["t"], a["tau"]
    error = np.abs(a["q_desired"] - a["q"]).max(axis=1)
    rate = np.abs(np.diff(tau, axis=0)).max(axis=1) / np.diff(t)
    at = {f"{s:g}": float(error[min(len(t) - 1, np.searchsorted(t, s - 1e-9))]) for s in START_TIMES}
    driver = outcome.metrics.driver
    return {"label": label, "overrides": sets, "status": outcome.status.value, "error_at": at,
            "command_rate_max_first_0.1s": float(rate[t[1:] <= 0.1 + 1e-9].max()),
            "command_rate_p99_after_1s": float(np.percentile(rate[t[1:] >= 1.0], 99)),
            "rate_limited_ticks": None if driver is None else driver.rate_limited_ticks}


def _late(case: tuple[str, int]) -> dict:
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation import simulate

    label, seed = case
    preset, sets, driver = LATE[label]
    share = LATE_SHARE if seed else 0.0
    outcome = simulate(load_scenario(preset, [*sets, "driver=" + driver.format(share=share, seed=seed)]))
    a = outcome.arrays
    after = a["t"] > 0.5
    return {"label": label, "seed": seed, "share": share, "status": outcome.status.value,
            "steady_rms_worst": outcome.metrics.worst("steady_rms_error"),
            "max_error_after_0.5s": float(np.abs(a["q_desired"] - a["q"])[after].max()),
            "dropped_ticks": outcome.metrics.driver.dropped_ticks}


def late_runs(jobs: int) -> list[dict]:
    cases = [(label, seed) for label in LATE for seed in (0, *LATE_SEEDS)]
    with ProcessPoolExecutor(jobs) as pool:
        return list(pool.map(_late, cases))


def _late_markdown(rows: list[dict]) -> list[str]:
    lines = [(f"| Panda, 16 s, {LATE_SHARE:.2%} of the commands lost (reused), seeds {LATE_SEEDS[0]} to "
             f"{LATE_SEEDS[-1]} | none lost: steady RMS, worst joint [rad] | lost: steady RMS median / worst [rad] | "
             "worst / none lost | largest error after 0.5 s, none lost / worst seed [rad] | commands lost, median | "
             "status not ok |"), "|---|---|---|---|---|---|---|"]
    for label in dict.fromkeys(r["label"] for r in rows):
        clean = next(r for r in rows if r["label"] == label and r["seed"] == 0)
        lossy = [r for r in rows if r["label"] == label and r["seed"] != 0]
        rms = [r["steady_rms_worst"] for r in lossy]
        bad = sum(r["status"] != "ok" for r in lossy)
        lines.append(f"| {label} | {_fmt(clean['steady_rms_worst'])} | {_fmt(float(np.median(rms)))} / "
                     f"{_fmt(max(rms))} | {max(rms) / clean['steady_rms_worst']:.2f} | "
                     f"{_fmt(clean['max_error_after_0.5s'], 3)} / {_fmt(max(r['max_error_after_0.5s'] for r in lossy), 3)}"
                     f" | {np.median([r['dropped_ticks'] for r in lossy]):g} | {bad} of {len(lossy)} |")
    return lines


def _fmt(x, digits=4) -> str:
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}g}"


def markdown(results: dict) -> str:
    lines = [("| Panda, 16 s, in process | status | steady RMS, worst joint [rad] | rate-limited ticks after 1 s "
             "(share) | in the first second | applied torque rate, p99 over the run, worst joint [N m/s] |"),
             "|---|---|---|---|---|---|"]
    for r in results["runs"]:
        d = r["driver"]
        if d is None:
            limited = first = "– (no driver)"
        else:
            late = d["rate_limited_ticks_after_1s"]
            limited = f"{late} ({100 * late / max(1, d['ticks'] - 1000):.2f} %)"
            first = str(d["rate_limited_ticks"] - late)
        lines.append(f"| {r['label']} | {r['status']} | {_fmt(r['steady_rms_worst'])} | {limited} | {first} | "
                     f"{_fmt(r['run_torque_rate_p99_worst'])} |")
    s = results["lockstep"]
    diff = max(s["max_abs_diff"].values())
    lines += ["", ("| lock-step `afofc arm` + `afofc control` (memq) | status | steady RMS, worst joint [rad] | "
              "bit-equal to in process (max abs diff of q, q', applied torque) | the driver's counts equal |"),
              "|---|---|---|---|---|",
              (f"| {s['label']} | {s['status']} | {_fmt(s['steady_rms_worst'])} | "
              f"{'yes' if s['bit_equal'] else 'no'} ({diff:g}) | {'yes' if s['driver_equal'] else 'no'} |")]
    lines += ["", "| the first 4.5 s of the square wave, the Panda | status | worst joint's error at "
              + " / ".join(f"{s:g}" for s in START_TIMES) + " s [rad] | commanded torque rate, largest in the first "
              "0.1 s [N m/s] | its p99 after 1 s [N m/s] | rate-limited ticks (of 4500) |",
              "|---|---|---|---|---|---|"]
    for r in results["start"]:
        errors = " / ".join(_fmt(e, 2) for e in r["error_at"].values())
        limited = "– (no driver)" if r["rate_limited_ticks"] is None else str(r["rate_limited_ticks"])
        lines.append(f"| {r['label']} | {r['status']} | {errors} | {_fmt(r['command_rate_max_first_0.1s'], 4)} | "
                     f"{_fmt(r['command_rate_p99_after_1s'], 3)} | {limited} |")
    if "late" in results:
        lines += ["", *_late_markdown(results["late"])]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--render", action="store_true", help="only rewrite measurements.md from the json")
    parser.add_argument("--late-only", action="store_true", help="only the LATE rows, into the json as it is")
    args = parser.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    if args.late_only:
        results = json.loads((OUT / "measurements.json").read_text())
        results["late"] = late_runs(args.jobs)
        (OUT / "measurements.json").write_text(json.dumps(results, indent=1) + "\n")
    elif not args.render:
        with ProcessPoolExecutor(args.jobs) as pool:
            lockstep = pool.submit(_lockstep, LOCKSTEP)
            runs = list(pool.map(_run, RUNS))
            start = list(pool.map(_start, START))
            results = {"runs": runs, "lockstep": lockstep.result(), "start": start}
        results["late"] = late_runs(args.jobs)
        (OUT / "measurements.json").write_text(json.dumps(results, indent=1) + "\n")
    results = json.loads((OUT / "measurements.json").read_text())
    (OUT / "measurements.md").write_text(markdown(results))
    print(markdown(results))


if __name__ == "__main__":
    main()
