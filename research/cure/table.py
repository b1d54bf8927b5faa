"""docs/results/cure/table.md from the candidates' result files (docs/results/cure/*.json, made by measure.py):
per candidate and sensor set, the successes of 16, the runs that track (steady RMS <= 0.01 rad), and the ranges of
the worst joint's whole-run chatter share and 99th-percentile torque rate over its limit.

    python research/cure/table.py

and docs/results/cure/per-arm.md: the successes per arm of main's preset and of the shipped one;
docs/results/cure/square-wave.md: arm-output-feedback's square wave on the arms table's arms (arms_check.py);
docs/results/cure/square-wave-beyond.md: the same square wave one step away from that table (square_wave_beyond.py).
"""

import json
from pathlib import Path

RESULTS = Path(__file__).resolve().parents[2] / "docs" / "results" / "cure"
ORDER = ["baseline", "scale-w100", "tustin", "eps3", "w100-gamma1e6", "w100-gamma3e5", "w100-gamma3e5-eps3",
         "shipped-arm-sines"]
# issue 33's values, which a row made on the cured tree with --issue33 gives back first (measure.ISSUE33): not shown
ISSUE33 = {"controller.fuzzy.gamma=3.0e6", "controller.joint_scale.damping_frequency=20.0", "observer.eps=0.001",
           "controller.joint_scale.posture=centre"}
SENSOR_NAMES = {"ideal": "ideal", "encoder": "encoder 2^17, one tick late", "payload": "1.5 kg payload at 4 s"}


def _range(lo, hi, fmt):
    return "–" if lo is None else f"{fmt.format(lo)} to {fmt.format(hi)}"


def table() -> str:
    files = {p.stem: json.loads(p.read_text()) for p in sorted(RESULTS.glob("*.json"))
             if not p.stem.startswith("square-wave-")
             and p.stem not in ("panda-circle", "two-link", "posture-scale", "payload-inertia", "start-burst")}
    names = [n for n in ORDER if n in files] + sorted(n for n in files if n not in ORDER)
    lines = [("| candidate | overrides | sensing | success | tracks | chatter above 20 Hz, worst joint | "
             "p99 torque rate / limit, worst joint |"), "|---|---|---|---|---|---|---|"]
    for name in names:
        data = files[name]
        overrides = "<br>".join(f"`{s}`" for s in data["set"] if s not in ISSUE33) or f"(`{data['preset']}` as it is)"
        for sensor, s in data["summary"].items():
            lines.append(f"| {name} | {overrides} | {SENSOR_NAMES.get(sensor, sensor)} "
                         f"| {s['success']} of {s['cases']} "
                         f"| {s['tracking']} of {s['cases']} | {_range(s['chatter_min'], s['chatter_max'], '{:.1%}')} "
                         f"| {_range(s['rate_ratio_min'], s['rate_ratio_max'], '{:.2f}x')} |")
            overrides = ""
    return "\n".join(lines) + "\n"


def per_arm(names=("baseline", "w100-gamma3e5-eps3")) -> str:
    """Successes per arm (of 4) and sensor set, for the named candidates."""
    files = {n: json.loads((RESULTS / f"{n}.json").read_text()) for n in names if (RESULTS / f"{n}.json").exists()}
    arms = sorted({r["arm"] for data in files.values() for r in data["rows"]})
    lines = ["| candidate | sensing | " + " | ".join(arms) + " |", "|---|---|" + "---|" * len(arms)]
    for name, data in files.items():
        for sensor in data["summary"]:
            cells = []
            for arm in arms:
                rows = [r for r in data["rows"] if r["arm"] == arm and r["sensor"] == sensor]
                cells.append(f"{sum(r['success'] for r in rows)} of {len(rows)}")
            lines.append(f"| {name} | {SENSOR_NAMES.get(sensor, sensor)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def square_wave() -> str:
    """The square wave of arm-output-feedback on docs/arms.md's arms (arms_check.py), per settings file."""
    lines = [("| settings | arm | status | steady RMS [rad] | chatter above 20 Hz, whole run | "
              "p99 torque rate / limit |"),
             "|---|---|---|---|---|---|"]
    for path in sorted(RESULTS.glob("square-wave-*.json")):
        if path.stem == "square-wave-beyond":
            continue
        data = json.loads(path.read_text())
        name = path.stem.removeprefix("square-wave-")
        for r in data["rows"]:
            lines.append(f"| {name} | {r['arm']} | {r['status']} | {r['steady_rms']:.4f} | {r['run_chatter']:.1%} "
                         f"| {r['rate_ratio']:.2f}x |")
            name = ""
    return "\n".join(lines) + "\n"


def square_wave_beyond() -> str:
    """Per settings row of square-wave-beyond.json and group of cases: the successes (status ok, worst steady RMS
    <= 0.01 rad, whole-run chatter <= 5 %), the worst steady RMS, the largest error and the worst whole-run chatter."""
    data = json.loads((RESULTS / "square-wave-beyond.json").read_text())
    lines = [("| settings | cases | successes | not ok (status) | steady RMS, worst [rad] | largest error, worst "
              "[rad] | chatter above 20 Hz, whole run, worst |"), "|---|---|---|---|---|---|---|"]
    for settings in data["settings"]:
        mine = [r for r in data["rows"] if r["settings"] == settings]
        name = settings
        for group in dict.fromkeys(r["group"] for r in mine):
            rows = [r for r in mine if r["group"] == group]
            arms = ", ".join(dict.fromkeys(r["arm"] for r in rows))
            lines.append(f"| {name} | {group} ({len(rows)}: {arms}) | {sum(r['success'] for r in rows)} | "
                         f"{sum(r['status'] != 'ok' for r in rows)} | {max(r['steady_rms'] for r in rows):.4f} | "
                         f"{max(r['max_error'] for r in rows):.3f} | {max(r['run_chatter'] for r in rows):.1%} |")
            name = ""
        lines.append(f"|  | all | **{sum(r['success'] for r in mine)} of {len(mine)}** |  |  |  |  |")
    return "\n".join(lines) + "\n"


def panda_circle() -> str:
    """The Panda's hand circle (examples/task_space.py's task) under each settings row of panda-circle.json."""
    data = json.loads((RESULTS / "panda-circle.json").read_text())
    lines = [("| settings | status | hand error steady RMS [mm] | max [mm] | chatter above 20 Hz, steady | whole run "
             "| p99 torque rate / 1000 N m/s |"), "|---|---|---|---|---|---|---|"]
    for r in data["rows"]:
        lines.append(f"| {r['settings']} | {r['status']} | {r['frame_error_steady_rms'] * 1e3:.2f} "
                     f"| {r['frame_error_steady_max'] * 1e3:.2f} | {r['steady_chatter']:.1%} | {r['run_chatter']:.1%} "
                     f"| {r['rate_ratio']:.2f}x |")
    return "\n".join(lines) + "\n"


def two_link() -> str:
    """tuned-output-feedback (the 2-DOF arm) under the compare spec's sensing, per observer option (two-link.json)."""
    data = json.loads((RESULTS / "two-link.json").read_text())
    lines = ["| sensing | observer | status | steady RMS [rad] | chatter above 20 Hz, steady | whole run |",
             "|---|---|---|---|---|---|"]
    for r in data["rows"]:
        lines.append(f"| {r['condition']} | {r['observer']} | {r['status']} | {r['steady_rms']:.4f} "
                     f"| {r['steady_chatter']:.1%} | {r['run_chatter']:.1%} |")
    return "\n".join(lines) + "\n"


def main():
    (RESULTS / "table.md").write_text(table())
    (RESULTS / "per-arm.md").write_text(per_arm())
    (RESULTS / "square-wave.md").write_text(square_wave())
    (RESULTS / "square-wave-beyond.md").write_text(square_wave_beyond())
    (RESULTS / "panda-circle.md").write_text(panda_circle())
    (RESULTS / "two-link.md").write_text(two_link())


if __name__ == "__main__":
    main()
