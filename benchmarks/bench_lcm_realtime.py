"""`afofc control --realtime` against the arm on a real clock (docs: On an arm, "Realtime"): the Panda, the generic
preset, two processes on udpm inside a private network namespace, in lock-step and realtime.

Run: .venv/bin/python benchmarks/bench_lcm_realtime.py [--duration S] [--baseline TREE] [--name NAME]

Rows, interleaved in one run (the machine is shared: each row has its load average):
- lockstep: the reference tracking (and the controller's compute without the wall clock's pressure);
- realtime (``--repeat`` N of them): the arm `--pace realtime --cpu 0` (SCHED_FIFO 90), the controller
  `--realtime --cpu 1` (SCHED_FIFO 80, memory locked, idle states off, the garbage collector off for the loop);
- the host's floor: a lone SCHED_FIFO process that only sleeps to each millisecond, on each core in turn;
- with ``--baseline TREE`` (e.g. /work/main): the same realtime run of that tree's code, without the realtime setup
  (its CLI has none), for the ratio within the run.
``--preset`` (default arm-output-feedback) and ``--driver`` (default ``!Direct {}``: the torque as
sent; ``--preset panda-output-feedback --driver '!Panda {}'``: libfranka's chain, which the Panda presets need: their
gravity compensation is the driver's). ``--repeat N``: N realtime rows, one after the other (the host's
noise differs from minute to minute; the table says how many meet issue 44's targets). Writes
docs/results/lcm/NAME.json and NAME.md (the page includes the table).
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

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "results" / "lcm"
URL = "udpm://239.255.76.67:7667?ttl=0"
NAMESPACE = "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec \"$@\""
PANDA = "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}"


def pair(tree: Path, name: str, sets: list[str], folder: Path, arm_extra: str, control_extra: str) -> dict:
    args = " ".join(f"--set '{s}'" for s in sets)
    cli = f"{sys.executable} -m afofc_drake.cli"
    script = (f"cd {tree} && {cli} arm {name} --lcm '{URL}' --out {folder}/arm {arm_extra} {args} > {folder}/arm.txt "
              f"2>&1 & cd {tree} && {cli} control {name} --lcm '{URL}' --out {folder}/control {control_extra} {args} "
              f"> {folder}/control.txt 2>&1; c=$?; wait $!; echo rc $? $c")
    load_start, start = os.getloadavg(), time.perf_counter()
    done = subprocess.run(["unshare", "-n", "bash", "-c", NAMESPACE, "bash", "bash", "-c", script], check=False,
                          capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(tree)})
    wall, load_end = time.perf_counter() - start, os.getloadavg()
    if not (folder / "arm" / "metrics.json").exists() or not (folder / "control" / "metrics.json").exists():
        raise RuntimeError(done.stdout + done.stderr + (folder / "arm.txt").read_text()[-3000:]
                           + (folder / "control.txt").read_text()[-3000:])
    arm = json.loads((folder / "arm" / "metrics.json").read_text())
    control = json.loads((folder / "control" / "metrics.json").read_text())
    return {"steady_rms_error_worst": max(arm["steady_rms_error"]) if arm["fault"] is None else None,
            "fault": arm["fault"], "message": arm["message"], "arm_timing": arm["timing"],
            "controller_timing": control["timing"], "wall_s": wall, "load_start": load_start, "load_end": load_end,
            "exit_codes": done.stdout.split("rc ")[-1].split()[:2] if "rc " in done.stdout else None,
            "control_lines": [line for line in (folder / "control.txt").read_text().splitlines()
                              if "realtime:" in line]}


SLEEPER = """
import json, sys, time
import numpy as np
from afofc_drake.hardware.realtime import no_garbage_collection, request_realtime
from afofc_drake.simulation.timing import TimingHistogram
setup = request_realtime(90, int(sys.argv[1]))
late = np.empty(round(float(sys.argv[2]) * 1000))
with no_garbage_collection(setup):
    start = time.perf_counter()
    for k in range(late.size):
        due = start + (k + 1) * 1e-3
        if due > time.perf_counter():
            time.sleep(due - time.perf_counter())
        late[k] = time.perf_counter() - due
print(json.dumps({"grants": setup.to_dict(), "late": TimingHistogram.of(late).to_dict(),
                  "over_1ms": int((late > 1e-3).sum()), "over_5ms": int((late > 5e-3).sum())}))
"""


def sleeper(cpu: int, seconds: float) -> dict:
    """The host's floor: a lone SCHED_FIFO process (the arm's setup) that only sleeps to each millisecond on
    ``cpu``; how late it woke up."""
    done = subprocess.run([sys.executable, "-c", SLEEPER, str(cpu), str(seconds)], capture_output=True, text=True,
                          check=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    return {**json.loads(done.stdout), "load_start": os.getloadavg()}


# Issue 44's realtime targets: compute p99 and max [us], missed commands [share], tracking / lock-step.
TARGETS = {"p99_us": 300.0, "max_us": 1000.0, "missed_share": 0.005, "tracking_ratio": 1.5}


def misses(row: dict, reference: float) -> list[str]:
    """The targets a realtime row misses (none: it meets them all)."""
    if row["fault"] is not None:
        return ["faulted"]
    compute, a = row["controller_timing"]["compute"], row["arm_timing"]
    said = []
    if compute["p99_us"] > TARGETS["p99_us"]:
        said.append(f"compute p99 {compute['p99_us']:.0f} us")
    if compute["max_us"] > TARGETS["max_us"]:
        # Its CPU time says how much of that tick the controller ran: the rest it was not scheduled (preempted).
        cpu = row["controller_timing"]["compute_cpu"]["max_us"]
        said.append(f"compute max {compute['max_us']:.0f} us (its CPU time at most {cpu:.0f} us)")
    if a["missed_share"] > TARGETS["missed_share"]:
        said.append(f"missed {100 * a['missed_share']:.2f} %")
    if row["steady_rms_error_worst"] / reference > TARGETS["tracking_ratio"]:
        said.append(f"tracking {row['steady_rms_error_worst'] / reference:.3g}x")
    return said


def markdown(result: dict) -> str:
    sets = result["command"].split("--realtime --cpu 1 ", 1)[1]  # the --set options both processes take
    name = result.get("preset", "arm-output-feedback")
    lines = [f"`afofc arm {name} --pace realtime --cpu 0 --lcm '{URL}' --out F {sets}` and", "",
             f"`afofc control {name} --realtime --cpu 1 --lcm '{URL}' --out F {sets}`", "",
             ("| run (the Panda) | steady RMS, worst joint [rad] | tracking / lock-step | controller compute p50 / p99 "
              "/ max [us] | its CPU time p50 / p99 / max [us] | then its update p50 / max [us] | command lateness p50 / p99 "
              "/ max [us] | missed commands | longest lost run [ticks] | arm tick overruns | arm clock slip [ms] | "
              "load average (1 min) |"),
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    reference = result["rows"]["lockstep"]["steady_rms_error_worst"]
    for label, row in result["rows"].items():
        a, t = row["arm_timing"], row["controller_timing"]
        c, cpu, late = t["compute"], t["compute_cpu"], t.get("lateness")
        slip = f"{1e3 * a['clock_slip']:.1f}" if "clock_slip" in a else "-"  # an older file has none
        tracking = f"{row['steady_rms_error_worst']:.4g}" if row["fault"] is None else f"fault: {row['message']}"
        ratio = f"{row['steady_rms_error_worst'] / reference:.3g}" if row["fault"] is None and reference else "-"
        # Lateness needs a clock: in lock-step the arm waits for each command.
        late_text = f"{late['p50_us']:.0f} / {late['p99_us']:.0f} / {late['max_us']:.0f}" \
            if late and late["count"] and label != "lockstep" else "-"
        update = t.get("update")  # an older file's controller had none (its update came with the next status)
        update_text = f"{update['p50_us']:.0f} / {update['max_us']:.0f}" if update and update["count"] else "-"
        lines.append(f"| {label} | {tracking} | {ratio} | {c['p50_us']:.0f} / {c['p99_us']:.0f} / {c['max_us']:.0f} | "
                     f"{cpu['p50_us']:.0f} / {cpu['p99_us']:.0f} / {cpu['max_us']:.0f} | {update_text} | {late_text} | "
                     f"{a['missed_commands']} of "
                     f"{a['ticks']} ({100 * a['missed_share']:.2f} %) | {a.get('longest_lost_run', '-')} | "
                     f"{a['tick_overruns']} | {slip} | {row['load_start'][0]:.1f} to {row['load_end'][0]:.1f} |")
    realtime = {label: row for label, row in result["rows"].items() if label.startswith("realtime")
                and "as it is" not in label}
    if reference and realtime:
        missed = {label: misses(row, reference) for label, row in realtime.items()}
        met = sum(not m for m in missed.values())
        lines += ["", (f"Issue 44's targets (compute p99 <= {TARGETS['p99_us']:.0f} us and max <= "
                       f"{TARGETS['max_us'] / 1000:g} ms, missed commands <= {100 * TARGETS['missed_share']:g} %, "
                       f"tracking <= {TARGETS['tracking_ratio']:g}x lock-step): met by {met} of {len(realtime)} "
                       "realtime runs") + ("." if met == len(realtime) else "; " + "; ".join(
                           f"{label} misses {', '.join(m)}" for label, m in missed.items() if m) + ".")]
    for label, row in result["rows"].items():
        grants = row["controller_timing"].get("realtime")
        if grants:
            said = "; ".join(f"{name} {'yes' if g['granted'] else 'no'} ({g['detail']})" for name, g in grants.items())
            lines += ["", f"{label}, what the controller got: {said}."]
        hist = row["controller_timing"]["compute"]
        if "counts" in hist:
            bins = ", ".join(f"[{lo:g}, {hi if hi is not None else 'inf'}) {n}" for lo, hi, n in
                             zip(hist["edges_us"], hist["edges_us"][1:], hist["counts"]) if n)
            lines += ["", f"{label}, controller compute histogram [us]: {bins}."]
    for label, floor in result.get("sleepers", {}).items():
        late = floor["late"]
        lines += ["", (f"Just after, a lone SCHED_FIFO process that only sleeps to each millisecond ({label}, "
                       f"{late['count'] / 1000:g} s): woke up late by p50 / p99 / max {late['p50_us']:.0f} / "
                       f"{late['p99_us']:.0f} / {late['max_us']:.0f} us, over 1 ms {floor['over_1ms']} times, "
                       f"over 5 ms {floor['over_5ms']}.")]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=16.0)
    parser.add_argument("--baseline", type=Path, help="another tree (e.g. /work/main) run realtime as it is")
    parser.add_argument("--name", default="realtime-direct")
    parser.add_argument("--preset", default="arm-output-feedback")
    parser.add_argument("--repeat", type=int, default=1, help="realtime rows, one after the other")
    parser.add_argument("--driver", default="!Direct {}", help="the scenario's driver: field (YAML)")
    parser.add_argument("--markdown-only", action="store_true", help="rewrite NAME.md from NAME.json")
    parser.add_argument("--keep", type=Path, help="keep each row's two run folders and logs under KEEP/ROW")
    args = parser.parse_args()
    if args.markdown_only:
        (OUT / f"{args.name}.md").write_text(markdown(json.loads((OUT / f"{args.name}.json").read_text())))
        return
    sets = [PANDA, f"driver={args.driver}", f"duration={args.duration:g}", f"steady_start={args.duration / 2:g}"]
    result = {"command": f"afofc arm {args.preset} --pace realtime --cpu 0 / afofc control {args.preset} "
                         "--realtime --cpu 1 " + " ".join(f"--set '{s}'" for s in sets), "preset": args.preset,
              "rows": {}}
    runs = {"lockstep": (ROOT, "--pace lockstep", "")}
    for k in range(args.repeat):
        runs["realtime" if args.repeat == 1 else f"realtime {k + 1}"] = (ROOT, "--pace realtime --cpu 0",
                                                                        "--realtime --cpu 1")
    if args.baseline:
        runs[f"realtime, {args.baseline} as it is"] = (args.baseline, "--pace realtime", "")
    for label, (tree, arm_extra, control_extra) in runs.items():
        with tempfile.TemporaryDirectory() as tmp:
            result["rows"][label] = pair(tree, args.preset, sets, Path(tmp), arm_extra, control_extra)
            if args.keep:
                shutil.copytree(tmp, args.keep / label.replace(" ", "-"), dirs_exist_ok=True)
        print(label, json.dumps({k: v for k, v in result["rows"][label].items() if "timing" not in k}), flush=True)
    # The host's own floor, on each core the pair ran on.
    result["sleepers"] = {f"CPU {cpu}": sleeper(cpu, args.duration) for cpu in (0, 1)}
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / f"{args.name}.json").write_text(json.dumps(result, indent=1) + "\n")
    (OUT / f"{args.name}.md").write_text(markdown(result))


if __name__ == "__main__":
    main()
