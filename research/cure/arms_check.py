"""The generic preset with candidate overrides on docs/arms.md's arms (square wave, its shipped task): worst steady RMS,
whole-run chatter share and p99 torque rate over the limit, at a 1 ms log (the Panda held to 1000 N m/s).

    PYTHONPATH=. python research/cure/arms_check.py [--set k=v ...] [--out docs/results/cure/square-wave-NAME.json]
"""
import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # research/, for refresh_results
from refresh_results import GENERIC_ARMS


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--arms", default=",".join(GENERIC_ARMS))
    p.add_argument("--out", help="a JSON file for the rows (docs/results/cure/square-wave-NAME.json)")
    a = p.parse_args()
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation import simulate
    rows = []
    for name in a.arms.split(","):
        extra = ["smoothness.rate_limit=[1000.0]"] if name == "panda" else []
        r = simulate(load_scenario("arm-output-feedback", [GENERIC_ARMS[name], "log_period=0.001", *extra, *a.set]))
        m, s = r.metrics, r.metrics.smoothness
        rate = max(x / lim for x, lim in zip(s.run_torque_rate, s.torque_rate_limit))
        rows.append({"arm": name, "status": str(r.status.value), "steady_rms": max(m.steady_rms_error),
                     "steady_chatter": max(s.chatter_share), "run_chatter": max(s.run_chatter_share),
                     "rate_ratio": rate})
        print(json.dumps(rows[-1]), flush=True)
    if a.out:
        with open(a.out, "w") as f:
            json.dump({"preset": "arm-output-feedback", "set": a.set, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
