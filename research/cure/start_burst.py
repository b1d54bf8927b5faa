"""When the bench's torque-rate failures pass their limit: each run of the committed bench that fails on its torque
rate alone (docs/results/bench/bench.csv, reason "torque rate"), replayed, its worst joint's ticks past the limit
split at 1 s, its 99th-percentile rate over the whole run (the bench's rule, start included) and from 1 s on, and
when the robust term's theta_s first reaches its bound (hi + delta).

    PYTHONPATH=. .venv/bin/python research/cure/start_burst.py   # docs/results/cure/start-burst.{json,md}
"""

import csv
import json
import pathlib

import numpy as np

from afofc_drake.simulation import simulate
from afofc_drake.simulation.metrics import torque_rate_quantile
from afofc_drake.studies.bench import bench_cases, load_bench_spec

ROOT = pathlib.Path(__file__).resolve().parents[2]
RESULTS = ROOT / "docs" / "results" / "cure"
SPEC = ROOT / "specs" / "bench" / "default.yaml"
BENCH = ROOT / "docs" / "results" / "bench" / "bench.csv"
SPLIT = 1.0  # [s] the start, as the driver's late count (diagrams.drivers.chain.COUNT_AFTER) leaves it out


def measure(case) -> dict:
    outcome = simulate(case.scenario)
    s, a = outcome.metrics.smoothness, outcome.arrays
    t, tau = a["t_tick"], a["tau_tick"]
    period = s.torque_sample_period
    limit = np.array(s.torque_rate_limit)
    j = int(np.argmax(np.array(s.run_torque_rate) / limit))  # the worst joint, as the bench judges it
    rate = np.abs(np.diff(tau[:, j])) / period
    past = rate > limit[j]
    late = t[1:] >= SPLIT
    robust = case.scenario.controller.robust
    bound = robust.hi + robust.delta
    at_bound = np.flatnonzero(a["theta_s"] >= 0.99 * bound)
    return {"run": case.run, "status": str(outcome.status), "joint": j + 1, "limit": float(limit[j]),
            "ratio_whole_run": float(s.run_torque_rate[j] / limit[j]),
            "ratio_from_1s": float(torque_rate_quantile(tau[t >= SPLIT][:, [j]], period, s.rate_share)[0] / limit[j]),
            "ticks_past": int(past.sum()), "ticks_past_before_1s": int((past & ~late).sum()),
            "ticks_allowed": round((1 - s.rate_share) * rate.size),
            "first_past_s": float(t[1:][past][0]) if past.any() else None,
            "last_past_s": float(t[1:][past][-1]) if past.any() else None,
            "theta_s_at_bound_s": float(a["t"][at_bound[0]]) if at_bound.size else None}


def markdown(rows: list[dict]) -> str:
    lines = [("| run | joint | p99 rate / limit, whole run | from 1 s on | ticks past the limit (of them before 1 s; "
              "about what the rule allows) | first / last past [s] | theta_s at its bound from [s] |"),
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        span = "-" if r["first_past_s"] is None else f"{r['first_past_s']:.3f} / {r['last_past_s']:.3f}"
        bound = "-" if r["theta_s_at_bound_s"] is None else f"{r['theta_s_at_bound_s']:.2f}"
        lines.append(f"| `{r['run']}` | {r['joint']} | {r['ratio_whole_run']:.3g} | {r['ratio_from_1s']:.3g} | "
                     f"{r['ticks_past']} ({r['ticks_past_before_1s']}; {r['ticks_allowed']}) | {span} | {bound} |")
    lines += ["", ("Each run of `docs/results/bench/bench.csv` that fails on its torque rate, replayed: its worst joint, "
                   "the 99th percentile of its torque rate over the whole run (the bench's rule) and over t >= 1 s, "
                   "against its limit. `research/cure/start_burst.py`."), ""]
    return "\n".join(lines)


def main() -> None:
    spec = load_bench_spec(SPEC)
    failing = {r["run"] for r in csv.DictReader(BENCH.open()) if r["reason"] == "torque rate"}
    rows = []
    for case in bench_cases(spec):
        if case.run in failing:
            rows.append(measure(case))
            print(rows[-1], flush=True)
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "start-burst.json").write_text(json.dumps({"split_s": SPLIT, "runs": rows}, indent=1) + "\n")
    (RESULTS / "start-burst.md").write_text(markdown(rows))


if __name__ == "__main__":
    main()
