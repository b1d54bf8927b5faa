"""A continuous loop that reads a sampled encoder, on the sample grid (``simulation.simulator.sample_grid_step``)
and off it (the scenario's own error-controlled settings), each against the same run at accuracy 1e-7 off the
grid: how far each is from it, in how many steps.

Run: .venv/bin/python research/bench_sample_grid.py [--duration S] [--out FILE]   (default 4 s; FILE default
docs/results/peers/sample_grid.md, which docs/benchmarks.md includes)

Rows: Slotine-Li on the UR5 (the any-arm compare spec's row) under the encoder, noise and delay, and the paper's
output-feedback preset under the encoder and the noise.
"""

import copy
import os
import sys
import time
from pathlib import Path

import numpy as np

# the benchmarks' shared glue (timing, bench_tick)
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from timing import write_table

from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.scenario import apply_overrides, load_scenario
from afofc_drake.simulation import apply_simulator_config, collect_arrays, make_simulator
from afofc_drake.simulation.simulator import sample_grid_step
from afofc_drake.studies.compare import ANY_ARM_SPEC, compare_cases, load_compare_spec

OUT = Path(__file__).resolve().parents[1] / "docs" / "results" / "peers" / "sample_grid.md"
REFERENCE_ACCURACY = 1e-7


def run(scenario, config=None) -> tuple[np.ndarray, int, float]:
    """(q, steps, wall [s]) of the scenario, on ``config`` (a SimulatorConfig) instead of what make_simulator sets."""
    loop = make_closed_loop_diagram(scenario)
    simulator = make_simulator(loop, scenario)
    if config is not None:
        apply_simulator_config(config, simulator)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(scenario.duration)
    wall = time.perf_counter() - start
    return collect_arrays(loop, simulator.get_context())["q"], simulator.get_integrator().get_num_steps_taken(), wall


def cases(duration: float) -> list[tuple[str, object]]:
    short = [f"duration={duration}", f"steady_start={duration / 2}"]
    spec = load_compare_spec(ANY_ARM_SPEC)
    spec.controllers = {"slotine-li": spec.controllers["slotine-li"]}
    spec.conditions = {k: v for k, v in spec.conditions.items() if k.startswith(("encoder", "noise", "delay"))}
    found = [(f"Slotine-Li on the UR5, {case.values['condition']}", apply_overrides(case.scenario, short))
             for case in compare_cases(load_scenario("ur5-output-feedback"), spec)[0]]
    for name, condition in (("encoder 4096 counts/rev", ["encoder.counts_per_rev=4096"]),
                            ("noise 1e-3 rad", ["encoder.noise_std=0.001", "encoder.seed=1"])):
        found.append((f"`paper-output-feedback`, {name}", load_scenario("paper-output-feedback", short + condition)))
    return found


def main(argv: list[str]) -> int:
    duration = float(argv[argv.index("--duration") + 1]) if "--duration" in argv else 4.0
    out = Path(argv[argv.index("--out") + 1]) if "--out" in argv else OUT
    load_start = os.getloadavg()[0]
    table = ["| run | on the sample grid | off it (error-controlled) |", "|---|---|---|"]
    for name, scenario in cases(duration):
        assert sample_grid_step(scenario) is not None, name
        reference = copy.copy(scenario.simulator)
        reference.accuracy = REFERENCE_ACCURACY
        reference.max_step_size = 0.9 * scenario.encoder.sample_period
        q_reference, reference_steps, _ = run(scenario, reference)
        cells = []
        for config in (None, scenario.simulator):
            q, steps, wall = run(scenario, config)
            cells.append(f"{steps} steps, {wall:.2f} s; max \\|q - q_ref\\| {np.max(np.abs(q - q_reference)):.1e} rad")
        table.append(f"| {name} | " + " | ".join(cells) + " |")
        print(table[-1], f"(reference: {reference_steps} steps)", flush=True)
    write_table(out, table, f"`research/bench_sample_grid.py --duration {duration:g}`: {duration:g} s runs; q_ref: the "
                f"same run off the grid at accuracy {REFERENCE_ACCURACY:g} (maximum step 0.9 sample periods)",
                load_start)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
