"""Every row of issue 37's table in one run: the Drake loops against hand-written peers, the discrete 1 kHz form
against the continuous one, a fresh process's first run, and Slotine-Li under the encoder, noise and delay.

Run: .venv/bin/python benchmarks/bench_peers.py [--repeat N] [--out FILE]   (best of N, default 3; FILE default
docs/results/peers/peers.md, which docs/benchmarks.md includes)

1. ur5-output-feedback in Drake (``simulate``, build excluded) against numpy_peer.py (numpy + Pinocchio's ABA, the
   same law and the same fixed RK3 steps), with their largest difference in q, and two floors: the Simulator on
   this loop's plant, state size and loggers with no controller and no Python, and the same with the law's own
   call each evaluation (its five inputs, its compiled kernel, its output): peer/that floor is the most peer/Drake
   could reach with every other block free.
2. paper-output-feedback (continuous, error-controlled) against scipy's RK45 at equal accuracy (the loosest
   tolerance whose error against scipy at 1e-10 is no larger than Drake's; bench_closed_loop.py), and the same two
   floors (its states flat, as the fused loop holds them), scaled to the loop's derivative evaluations.
3. paper-output-feedback and ur5-output-feedback in the discrete 1 kHz form (discrete plant, lagged) against their
   continuous runs, with bench_discrete.py's two floors (the loop with its controller computing nothing; the plant
   driven by one Python block that computes nothing, as the fused controller is one).
4. A fresh process's first 0.1 s run with a warm numba cache and with an empty one (bench_jit_startup.py).
5. Slotine-Li on the UR5 (the any-arm compare spec's row) under the encoder, noise and delay, against nominal, with
   its integrator steps and evaluations, each also off the sample grid (error-controlled, as before
   ``simulation.simulator.sample_grid_step``), and the floor of one RK3 step a sample.
Ratios are the figures to read: the machine is shared, so absolute seconds move from run to run (its speed was seen
to halve for tens of minutes with nothing else running); each table's rows, floors included, are timed in
interleaved rounds, best of each, so that a drift weighs on all of them alike. The load average at the start and
the end is written with the table.
"""

import os
import sys
import time
from pathlib import Path

import numpy as np
from bench_closed_loop import _timed_run, scipy_equal_accuracy
from bench_discrete import FORMS, loop_without_arithmetic, plant_with_python_blocks
from bench_jit_startup import fresh_processes
from numpy_peer import peer_loop
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource, Integrator
from timing import write_table

from afofc_drake.diagrams.plant import add_plant
from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import apply_simulator_config, make_simulator, simulate
from afofc_drake.simulation.simulator import sample_grid_step
from afofc_drake.studies.compare import ANY_ARM_SPEC, compare_cases, load_compare_spec

OUT = Path(__file__).resolve().parents[1] / "docs" / "results" / "peers" / "peers.md"


def best_wall(fn, repeat: int) -> tuple[float, object]:
    best, value = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - start)
    return best, value


def at_loop_evaluations(run, wall: float, evaluations: int) -> float:
    """A floor's wall time [s] scaled to the loop's derivative evaluations: an error-controlled floor (its plant
    falling freely under zero torque) takes other steps than the loop, and its cost goes by evaluation."""
    return wall * run.metrics.integrator["num_derivative_evaluations"] / evaluations


class _LawCall(LeafSystem):
    """The fused law's work alone: its five inputs (fixed values) evaluated and its compiled call made into a buffer of
    the law's output size, then an output of ``size`` numbers (zeros, so that the floor's states stay still) copied,
    once per evaluation of that output. ``law`` is the loop's ``controller_law``, whose kernel and records it
    calls."""

    def __init__(self, law, size: int):
        super().__init__()
        self._pass, self._records, self._zeros = law._pass, (law.controller, law.work), np.zeros(size)
        self._buffer = np.zeros(law.get_output_port().size())
        self.inputs = [self.DeclareVectorInputPort(law.get_input_port(i).get_name(), law.get_input_port(i).size())
                       for i in range(law.num_input_ports())]
        self.DeclareVectorOutputPort("rate", size, self._calc,
                                     prerequisites_of_calc={port.ticket() for port in self.inputs})

    def _calc(self, context, output):
        self._pass(self._buffer, *(port.Eval(context) for port in self.inputs), *self._records)
        output.SetFromVector(self._zeros)


def cpp_floor(run, nested: bool = False, with_law: bool = False) -> float:
    """Wall time [s], at the loop's evaluations (``at_loop_evaluations``), of the same plant, the same continuous
    state size as the loop (a C++ Integrator holding the controller's and the reference's part) and as many
    loggers, on the same integrator settings, with no controller and no Python: what the Simulator costs for this
    loop before any block computes anything.
    ``nested``: that Integrator inside a Diagram of its own, as the fuzzy controller's Theta is in the loop
    (each state element is then reached through one more level of Drake's Supervector).
    ``with_law``: the Integrator's rate comes from the loop's law called once per derivative evaluation
    (``_LawCall``, its inputs fixed at the loop's initial values): the loop with every block but the plant, the
    states' Integrator, the loggers and the law free, which bounds what removing the rest of the glue could give."""
    scenario = run.scenario
    loop = make_closed_loop_diagram(scenario)
    loop_context = loop.diagram.CreateDefaultContext()
    builder = DiagramBuilder()
    plant = add_plant(config=scenario.plant, builder=builder, home=scenario.home).plant
    size = loop_context.num_continuous_states() - plant.num_multibody_states()
    inner = DiagramBuilder() if nested else builder
    held = inner.AddSystem(Integrator(size))
    if with_law:
        law = loop.subsystem("controller_law")
        law_context = law.GetMyContextFromRoot(loop_context)
        rate = inner.AddSystem(_LawCall(law, size))
        for i, port in enumerate(rate.inputs):
            value = inner.AddSystem(ConstantVectorSource(law.get_input_port(i).Eval(law_context)))
            inner.Connect(value.get_output_port(), port)
    else:
        rate = inner.AddSystem(ConstantVectorSource(np.zeros(size)))
    inner.Connect(rate.get_output_port(), held.get_input_port())
    if nested:
        inner.ExportOutput(held.get_output_port(), "y")
        builder.AddSystem(inner.Build())
    torque = builder.AddSystem(ConstantVectorSource(np.zeros(plant.num_actuators())))
    builder.Connect(torque.get_output_port(), plant.get_actuation_input_port())
    return at_loop_evaluations(run, *_timed_run(builder, plant, run)[:2])


def interleaved(timed: dict, repeat: int) -> dict:
    """name -> (best wall time [s], the value of that call) over ``repeat`` rounds, each calling every timed function
    once in turn (each returns (wall, value)), so that a load that drifts over the run weighs on all of them."""
    best = {name: (np.inf, None) for name in timed}
    for _ in range(repeat):
        for name, fn in timed.items():
            wall, value = fn()
            if wall < best[name][0]:
                best[name] = (wall, value)
    return best


def simulated(scenario):
    """A timed call: simulate (build excluded), (wall [s], the run)."""
    def run():
        result = simulate(scenario)
        return result.wall_time_s, result
    return run


def counted(scenario, off_the_grid: bool = False):
    """A timed call: the scenario's loop on make_simulator's settings, or ``off_the_grid`` on the scenario's own
    error-controlled ones (as before ``sample_grid_step`` put a sampled encoder's continuous loop on the sample
    grid), build excluded: (wall [s], (derivative evaluations, steps))."""
    def run():
        loop = make_closed_loop_diagram(scenario)
        simulator = make_simulator(loop, scenario)
        if off_the_grid:
            apply_simulator_config(scenario.simulator, simulator)
        simulator.Initialize()
        start = time.perf_counter()
        simulator.AdvanceTo(scenario.duration)
        integrator = simulator.get_integrator()
        return time.perf_counter() - start, (integrator.get_num_derivative_evaluations(),
                                             integrator.get_num_steps_taken())
    return run


def slotine_li_walls(repeat: int) -> dict[str, tuple[float, int, int]]:
    """condition -> (best wall time [s], derivative evaluations, steps) of the any-arm spec's Slotine-Li row on the
    UR5 (16 s runs), interleaved; each sensor condition also off the sample grid (its key + " off the grid")."""
    spec = load_compare_spec(ANY_ARM_SPEC)
    spec.controllers = {"slotine-li": spec.controllers["slotine-li"]}
    spec.conditions = {k: v for k, v in spec.conditions.items() if k.startswith(("nominal", "encoder", "noise", "delay"))}
    cases, _ = compare_cases(load_scenario("ur5-output-feedback"), spec)
    timed = {case.values["condition"]: counted(case.scenario) for case in cases}
    timed.update({case.values["condition"] + " off the grid": counted(case.scenario, off_the_grid=True)
                  for case in cases if sample_grid_step(case.scenario) is not None})
    return {name: (wall, *counts) for name, (wall, counts) in interleaved(timed, repeat).items()}


def main(argv: list[str]) -> int:
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
    out = Path(argv[argv.index("--out") + 1]) if "--out" in argv else OUT
    rows = []  # (work, this project, peer, ratio)

    def row(*cells: str) -> None:
        rows.append(cells)
        print(" | ".join(cells), flush=True)

    load_start = os.getloadavg()[0]
    scenario = load_scenario("ur5-output-feedback")
    run_peer, _ = peer_loop(scenario)
    first_run = simulate(scenario)  # the floors' scenario and evaluation count
    best = interleaved({"drake": simulated(scenario), "peer": lambda: best_wall(run_peer, 1),
                        "floor": lambda: (cpp_floor(first_run), None),
                        "law floor": lambda: (cpp_floor(first_run, with_law=True), None)}, repeat)
    (ur5, drake), (peer_wall, q_peer) = best["drake"], best["peer"]
    floor, with_law = best["floor"][0], best["law floor"][0]
    index = np.rint(drake.arrays["t"] / scenario.simulator.max_step_size).astype(int)
    agreement = float(np.max(np.abs(q_peer[index] - drake.arrays["q"])))
    row("`ur5-output-feedback`, 16 s", f"{ur5:.2f} s", f"numpy + Pinocchio, the same law and steps: {peer_wall:.2f} s "
        f"(max difference in q {agreement:.1e} rad)", f"peer/Drake **{peer_wall / ur5:.2f}**")
    row("floor: the Simulator on that loop's plant, state size and loggers, no Python", f"{floor:.2f} s", "",
        f"floor/Drake {floor / ur5:.2f}")
    row("floor: the same, with the law's call (its inputs evaluated, its kernel, its output) each evaluation",
        f"{with_law:.2f} s", "", f"peer/floor {peer_wall / with_law:.2f} (the most peer/Drake can reach)")

    paper_scenario = load_scenario("paper-output-feedback")
    first_run = simulate(paper_scenario)
    drake_err, tol, err, _, nfev = scipy_equal_accuracy(first_run, 1)  # the tolerance; timed below
    from scipy_loop import simulate_scipy  # (on the path scipy_equal_accuracy puts it on: it lives with its tests)
    best = interleaved({"drake": simulated(paper_scenario), "scipy": lambda: best_wall(
        lambda: simulate_scipy(paper_scenario, first_run.arrays["t"], rtol=tol, atol=tol, method="RK45"), 1),
        "floor": lambda: (cpp_floor(first_run), None),
        "law floor": lambda: (cpp_floor(first_run, with_law=True), None)}, repeat)
    (paper, _), (scipy_wall, _) = best["drake"], best["scipy"]
    flat, with_law = best["floor"][0], best["law floor"][0]
    row("`paper-output-feedback`, continuous", f"{paper:.2f} s (error {drake_err:.1e} rad)",
        f"scipy RK45 at equal accuracy (rtol {tol:.0e}, error {err:.1e} rad, {nfev} evaluations): {scipy_wall:.2f} s",
        f"scipy/Drake **{scipy_wall / paper:.2f}**")
    row("floor: the Simulator on that loop's plant, state size and loggers, no Python", f"{flat:.2f} s", "",
        f"floor/Drake {flat / paper:.2f}")
    row("floor: the same, with the law's call (its inputs evaluated, its kernel, its output) each evaluation",
        f"{with_law:.2f} s", "", f"scipy/floor {scipy_wall / with_law:.2f} (the most scipy/Drake can reach)")

    floors = {"the controller computing nothing": loop_without_arithmetic,
              "the plant and one Python block computing nothing":
                  lambda preset, repeat: plant_with_python_blocks(preset, repeat, blocks=1)}
    for preset in ("paper-output-feedback", "ur5-output-feedback"):
        timed = {"continuous": simulated(load_scenario(preset)),
                 "discrete": simulated(load_scenario(preset, FORMS["discrete (lagged)"]))}
        timed.update({name: (lambda floor=floor, preset=preset: (floor(preset, 1), None))
                      for name, floor in floors.items()})
        best = interleaved(timed, repeat)
        (base, _), (wall, _) = best["continuous"], best["discrete"]
        row(f"`{preset}`, discrete at 1 kHz", f"{wall:.2f} s", f"its continuous run (this pair): {base:.2f} s",
            f"discrete/continuous **{wall / base:.2f}**")
        for name in floors:
            low = best[name][0]
            row(f"floor: that discrete loop, {name}", f"{low:.2f} s", "", f"floor/continuous {low / base:.2f}")

    empty, *warm = fresh_processes("ur5-output-feedback")
    first = min(r["first"] for r in warm)
    second = min(r["second"] for r in warm)
    row("`ur5-output-feedback`, first 0.1 s run in a fresh process, warm numba cache", f"{first:.2f} s",
        f"the same run again: {second:.2f} s", f"**{first - second:+.2f} s** "
        f"(CPU {min(r['cpu'][1] for r in warm) - min(r['cpu'][2] for r in warm):+.2f} s)")
    said = "; ".join(empty["said"]) or "nothing"
    row("the same, empty cache (a fresh install)", f"{empty['first']:.2f} s (CPU {empty['cpu'][1]:.2f} s)",
        f"the terminal said: {said}", "")

    walls = slotine_li_walls(repeat)
    nominal, nominal_evaluations, nominal_steps = walls.pop("nominal")
    for condition, (wall, evaluations, steps) in walls.items():
        row(f"Slotine-Li on the UR5, {condition}", f"{wall:.2f} s ({steps} steps, {evaluations} evaluations)",
            f"nominal: {nominal:.2f} s ({nominal_steps} steps, {nominal_evaluations} evaluations)",
            f"**{wall / nominal:.2f}**")
    samples = round(16.0 / 0.001)
    row("floor: one RK3 step a sample (the integrator stops at every encoder sample), 3 evaluations a step",
        f"{3 * samples} evaluations", f"nominal: {nominal_evaluations}", f"floor/nominal {3 * samples / nominal_evaluations:.2f}")

    table = ["| work | this project | peer | ratio |", "|---|---|---|---|"]
    table += ["| " + " | ".join(cells) + " |" for cells in rows]
    write_table(out, table, f"`benchmarks/bench_peers.py --repeat {repeat}`, one run, best of {repeat} (each pair "
                "interleaved)", load_start)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
