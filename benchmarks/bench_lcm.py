"""The arm and its controller as two processes over LCM (docs: On an arm): lock-step equality and realtime timing.

Run: .venv/bin/python benchmarks/bench_lcm.py [--duration S] [--only equality|realtime]

Both run `afofc arm` and `afofc control` on udpm://239.255.76.67:7667?ttl=0 inside a private network namespace
(`unshare -rn`, multicast routed on its loopback only: no packet reaches the host's network).
- equality: the three scenarios of the issue in lock-step, each compared with the in-process discrete run of the
  same scenario (max |diff| of every logged array; 0 is bit-equal);
- realtime: the generic preset on the Panda (``--driver``, default its !Panda driver as shipped: gravity compensation,
  1000 N m/s), arm paced by the wall clock, against the same scenario in lock-step: the controller's compute time, the arm's
  command ages, missed and late commands, overruns, and the steady tracking of both.
Writes docs/results/lcm/{equality,realtime}.json and measurements.md (the page includes it), with the machine's
load average at the start and the end of each run: the figures depend on what else the machine runs.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "results" / "lcm"
URL = "udpm://239.255.76.67:7667?ttl=0"
NAMESPACE = "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec \"$@\""
DISCRETE = ["sampling.period=0.001", "sampling.plant=discrete"]
NO_GRAVITY = "driver=!Iiwa {gravity_compensation: false}"
PANDA = "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}"
EQUALITY = {
    "paper-output-feedback (discrete)": ("paper-output-feedback", [*DISCRETE, NO_GRAVITY]),
    "ur5-output-feedback (discrete)": ("ur5-output-feedback", [*DISCRETE, NO_GRAVITY]),
    "arm-output-feedback on the Panda": ("arm-output-feedback", [
        PANDA, "driver=!Panda {gravity_compensation: false, torque_rate_limit: 1.0e+12}"]),
}
ARRAYS = ("q", "v", "q_measured", "tau", "tau_applied")


def two_processes(name: str, sets: list[str], folder: Path, pace: str, require_ok: bool = True) -> dict:
    """Run the pair in a namespace; the two folders' metrics, their exit codes, the wall time and load averages.
    ``require_ok``: raise unless both exit 0 (a realtime run may fault: its folders are kept as data)."""
    args = " ".join(f"--set '{s}'" for s in sets)
    cli = f"{sys.executable} -m afofc_drake.cli"
    script = (f"{cli} arm {name} --lcm '{URL}' --out {folder}/arm --pace {pace} {args} > {folder}/arm.txt 2>&1 & "
              f"{cli} control {name} --lcm '{URL}' --out {folder}/control {args} > {folder}/control.txt 2>&1; "
              "c=$?; wait $!; echo rc $? $c")
    load_start, start = os.getloadavg(), time.perf_counter()
    done = subprocess.run(["unshare", "-rn", "bash", "-c", NAMESPACE, "bash", "bash", "-c", script], check=False,
                          capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    wall, load_end = time.perf_counter() - start, os.getloadavg()
    codes = done.stdout.split("rc ")[-1].split()[:2] if "rc " in done.stdout else []
    if (require_ok and "rc 0 0" not in done.stdout) or not (folder / "arm" / "metrics.json").exists():
        raise RuntimeError(done.stdout + done.stderr + (folder / "arm.txt").read_text()[-3000:]
                           + (folder / "control.txt").read_text()[-3000:])
    arm = json.loads((folder / "arm" / "metrics.json").read_text())
    control = json.loads((folder / "control" / "metrics.json").read_text())
    return {"arm": arm, "control": control, "wall_s": wall, "load_start": load_start, "load_end": load_end,
            "exit_codes": {"arm": codes[0] if codes else None, "control": codes[1] if len(codes) > 1 else None}}


def equality(duration: float) -> dict:
    rows = {}
    for label, (name, sets) in EQUALITY.items():
        sets = [*sets, f"duration={duration:g}", f"steady_start={duration / 2:g}"]
        in_process = simulate(load_scenario(name, sets))
        with tempfile.TemporaryDirectory() as tmp:
            run = two_processes(name, sets, Path(tmp), "lockstep")
            with np.load(Path(tmp) / "arm" / "log.npz") as arm, np.load(Path(tmp) / "control" / "log.npz") as ctl:
                diff = {k: float(np.max(np.abs(in_process.arrays[k] - arm[k]))) for k in ARRAYS}
                diff["controller tau"] = float(np.max(np.abs(in_process.arrays["tau"] - ctl["tau"])))
                equal = all(np.array_equal(in_process.arrays[k], arm[k]) for k in ARRAYS) and \
                    np.array_equal(in_process.arrays["tau"], ctl["tau"])
        rows[label] = {"command": f"afofc arm/control {name} " + " ".join(f"--set '{s}'" for s in sets),
                       "bit_equal": bool(equal), "max_abs_diff": diff, "ticks": run["arm"]["timing"]["ticks"],
                       "wall_s": run["wall_s"], "load_start": run["load_start"], "load_end": run["load_end"],
                       "compute": run["control"]["timing"]["compute"]}
        print(label, json.dumps(rows[label]), flush=True)
    return rows


def realtime(duration: float, driver: str) -> dict:
    name, sets = "arm-output-feedback", [PANDA, f"driver={driver}", f"duration={duration:g}",
                                         f"steady_start={duration / 2:g}"]
    result = {"command": f"afofc arm {name} --pace realtime / afofc control {name} "
                         + " ".join(f"--set '{s}'" for s in sets)}
    with tempfile.TemporaryDirectory() as tmp:
        result["lockstep"] = _summary(two_processes(name, sets, Path(tmp), "lockstep"))
    with tempfile.TemporaryDirectory() as tmp:
        result["realtime"] = _summary(two_processes(name, sets, Path(tmp), "realtime", require_ok=False))
    if result["realtime"]["fault"]:  # the same with a watchdog that lets the run finish, to measure it whole
        with tempfile.TemporaryDirectory() as tmp:
            result["realtime, watchdog 1 s"] = _summary(two_processes(
                name, [*sets, "driver.watchdog_age=1.0"], Path(tmp), "realtime", require_ok=False))
    print(json.dumps(result), flush=True)
    return result


def _summary(run: dict) -> dict:
    arm, control = run["arm"], run["control"]
    steady = arm.get("steady_rms_error", [float("nan")])
    return {"steady_rms_error_worst": max(steady) if arm["fault"] is None else None, "arm_timing": arm["timing"],
            "controller_timing": control["timing"], "wall_s": run["wall_s"], "load_start": run["load_start"],
            "load_end": run["load_end"], "fault": arm["fault"], "message": arm["message"],
            "exit_codes": run["exit_codes"]}


def markdown(equal: dict | None, rt: dict | None) -> str:
    lines = []
    if equal:
        lines += [("| scenario (lock-step, two processes on udpm) | ticks | bit-equal | max abs diff, any array | "
                  "controller compute p50 / p99 [us] | load average (1 min) |"), "|---|---|---|---|---|---|"]
        for label, row in equal.items():
            c = row["compute"]
            lines.append(f"| {label} | {row['ticks']} | {'yes' if row['bit_equal'] else 'no'} | "
                         f"{max(row['max_abs_diff'].values()):.3g} | {c['p50_us']:.0f} / {c['p99_us']:.0f} | "
                         f"{row['load_start'][0]:.1f} to {row['load_end'][0]:.1f} |")
        lines.append("")
    if rt:
        lines += [f"Driver: `{rt['command'].split('driver=')[1].split(chr(39))[0]}`.", "",
                  ("| the Panda, 16 s | steady RMS, worst joint [rad] | controller compute, wall (CPU) p50 / p99 / max [us] | "
                  "missed commands | command age [ticks]: count | tick overruns | rate-limited ticks | load average (1 min) |"),
                  "|---|---|---|---|---|---|---|---|"]
        for pace in [k for k in rt if k != "command"]:
            row = rt[pace]
            a, c = row["arm_timing"], row["controller_timing"]["compute"]
            ages = ", ".join(f"{k}: {v}" for k, v in a["command_age_ticks"].items())
            tracking = f"{row['steady_rms_error_worst']:.4g}" if row["steady_rms_error_worst"] is not None \
                else f"fault: {row['message']}"
            cpu = row["controller_timing"].get("compute_cpu")
            cpu_text = ""
            if cpu and cpu["count"]:
                cpu_text = f" (CPU time {cpu['p50_us']:.0f} / {cpu['p99_us']:.0f} / {cpu['max_us']:.0f})"
            lines.append(f"| {pace} | {tracking} | {c['p50_us']:.0f} / {c['p99_us']:.0f} / "
                         f"{c['max_us']:.0f}{cpu_text} | {a['missed_commands']} of {a['ticks']} "
                         f"({100 * a['missed_share']:.2f} %) | {ages} | {a['tick_overruns']} | {a['rate_limited_ticks']} | "
                         f"{row['load_start'][0]:.1f} to "
                         f"{row['load_end'][0]:.1f} |")
        for pace in [k for k in rt if k.startswith("realtime")]:
            if rt[pace]["steady_rms_error_worst"] is not None:
                ratio = rt[pace]["steady_rms_error_worst"] / rt["lockstep"]["steady_rms_error_worst"]
                lines += ["", f"{pace}: tracking / lock-step tracking (worst joint's steady RMS): {ratio:.3g}."]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=16.0)
    parser.add_argument("--only", choices=("equality", "realtime", "markdown"))
    parser.add_argument("--name", default="realtime", help="the realtime rows' file: docs/results/lcm/NAME.json")
    parser.add_argument("--driver", default="!Panda {}", help="the realtime runs' driver (default: the Panda's, "
                                                              "as shipped)")
    args = parser.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    if args.only in (None, "equality"):
        (OUT / "equality.json").write_text(json.dumps(equality(args.duration), indent=1) + "\n")
    if args.only in (None, "realtime"):
        (OUT / f"{args.name}.json").write_text(json.dumps(realtime(args.duration, args.driver), indent=1) + "\n")
    equal = json.loads((OUT / "equality.json").read_text()) if (OUT / "equality.json").exists() else None
    # Its own realtime files (bench_lcm_realtime.py's, with "rows", make their own tables).
    rows = [rt for rt in (json.loads(path.read_text()) for path in sorted(OUT.glob("realtime*.json")))
            if "rows" not in rt]
    (OUT / "measurements.md").write_text("\n".join(markdown(equal if i == 0 else None, rt)
                                                   for i, rt in enumerate(rows or [None])))


if __name__ == "__main__":
    main()
