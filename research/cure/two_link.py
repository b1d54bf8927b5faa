"""tuned-output-feedback (the 2-DOF arm, its own task) under the compare spec's noise and delay and the bench's
encoder (2^17 counts a turn read one tick late), with its observer as shipped, at three times its eps and stepped
by the bilinear map -> docs/results/cure/two-link.json (``research/cure/table.py`` makes two-link.md from it).

    PYTHONPATH=. .venv/bin/python research/cure/two_link.py [--jobs 2]
"""

import argparse
import json
import pathlib
from concurrent.futures import ProcessPoolExecutor

RESULTS = pathlib.Path(__file__).resolve().parents[2] / "docs" / "results" / "cure"
PRESET = "tuned-output-feedback"
CONDITIONS = {  # the bench's encoder, then the compare spec's noise and delay, as they are there
    "encoder 2^17, one tick late": ["encoder.counts_per_rev=131072", "encoder.delay_samples=1"],
    "noise 1e-3 rad": ["encoder.noise_std=0.001", "encoder.seed=1"],
    "delay 1 ms": ["encoder.delay_samples=1", "encoder.sample_period=0.001"],
}


def observers(eps: float) -> dict[str, list[str]]:
    return {"as shipped": [], "eps x3": [f"observer.eps={3 * eps:g}"], "tustin": ["observer.discretisation=tustin"]}


def run(case: tuple[str, str, list[str]]) -> dict:
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation import simulate

    condition, observer, sets = case
    outcome = simulate(load_scenario(PRESET, [*sets, "log_period=0.001"]))  # the steady RMS from a 1 ms log
    m, smooth = outcome.metrics, outcome.metrics.smoothness
    return {"condition": condition, "observer": observer, "set": sets, "status": str(outcome.status),
            "steady_rms": max(m.steady_rms_error), "steady_chatter": max(smooth.chatter_share),
            "run_chatter": max(smooth.run_chatter_share)}


def main() -> None:
    from afofc_drake.scenario import load_scenario

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    eps = load_scenario(PRESET).observer.eps
    cases = [(c, o, [*sets, *extra]) for c, sets in CONDITIONS.items() for o, extra in observers(eps).items()]
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(run, cases))
    (RESULTS / "two-link.json").write_text(json.dumps({"preset": PRESET, "eps": eps, "rows": rows}, indent=1) + "\n")
    print(f"wrote {RESULTS / 'two-link.json'} ({len(rows)} runs)")


if __name__ == "__main__":
    main()
