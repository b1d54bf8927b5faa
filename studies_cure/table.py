"""docs/results/cure/table.md from the candidates' result files (docs/results/cure/*.json, made by measure.py):
per candidate and sensor set, the successes of 16, the runs that track (steady RMS <= 0.01 rad), and the ranges of
the worst joint's whole-run chatter share and 99th-percentile torque rate over its limit.

    python studies_cure/table.py
"""

import json
from pathlib import Path

RESULTS = Path(__file__).resolve().parent.parent / "docs" / "results" / "cure"
ORDER = ["baseline", "scale-w100", "tustin", "eps3", "w100-gamma1e6", "w100-gamma3e5", "w100-gamma3e5-eps3"]
SENSOR_NAMES = {"ideal": "ideal", "encoder": "encoder 2^17, one tick late", "payload": "1.5 kg payload at 4 s"}


def _range(lo, hi, fmt):
    return "–" if lo is None else f"{fmt.format(lo)} to {fmt.format(hi)}"


def table() -> str:
    files = {p.stem: json.loads(p.read_text()) for p in sorted(RESULTS.glob("*.json"))}
    names = [n for n in ORDER if n in files] + sorted(n for n in files if n not in ORDER)
    lines = [("| candidate | overrides | sensing | success | tracks | chatter above 20 Hz, worst joint | "
             "p99 torque rate / limit, worst joint |"), "|---|---|---|---|---|---|---|"]
    for name in names:
        data = files[name]
        overrides = "<br>".join(f"`{s}`" for s in data["set"]) or "(main's preset)"
        for sensor, s in data["summary"].items():
            lines.append(f"| {name} | {overrides} | {SENSOR_NAMES.get(sensor, sensor)} | {s['success']} of {s['cases']} "
                         f"| {s['tracking']} of {s['cases']} | {_range(s['chatter_min'], s['chatter_max'], '{:.1%}')} "
                         f"| {_range(s['rate_ratio_min'], s['rate_ratio_max'], '{:.2f}x')} |")
            overrides = ""
    return "\n".join(lines) + "\n"


def main():
    (RESULTS / "table.md").write_text(table())


if __name__ == "__main__":
    main()
