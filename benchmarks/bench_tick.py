"""Where a derivative evaluation or a 1 kHz tick of the fused loop goes, microsecond by microsecond, in one run.

Run: .venv/bin/python benchmarks/bench_tick.py [--repeat N] [--duration S] [--out FILE]   (N rounds, each timing
once a round and the best of each kept, default 3; S default the presets' 16 s; FILE default
docs/results/peers/tick.md, which docs/benchmarks.md includes)
     .venv/bin/python benchmarks/bench_tick.py --blocks [--repeat N] [--out FILE]   (the 1 kHz tick block by block,
per arm: FILE default docs/results/peers/tick_blocks.md, which docs/benchmarks.md includes; ``block_costs``)
     .venv/bin/python benchmarks/bench_tick.py --fold [--against REV] [--repeat N] [--out FILE]   (the paper arm's
and the UR5's continuous and 1 kHz runs and the Panda's and xArm7's 1 kHz runs on REV, default 809cfd2, main before
the fold, and on this tree, in CPU time: FILE default docs/results/peers/tick_fold.md; ``fold_main``)
     .venv/bin/python benchmarks/bench_tick.py --floor [--repeat N] [--out FILE]   (the same runs on this tree beside
their plants alone, in CPU time: FILE default docs/results/peers/tick_floor.md; ``floor_main``)

For ur5-output-feedback and paper-output-feedback, continuous and discrete at 1 kHz (lagged), the run's wall time (the
run as ``simulate`` makes it, build excluded) per derivative evaluation (continuous) or per tick (discrete), split into:
- ``controller_law``'s input Evals (five; one for the sampled output-feedback form's), which compute on demand the
  C++ blocks upstream of it (the encoder, the reference, the position error, the observer), the view of its output's
  buffer it writes into, and its compiled call (``laws.controller_kernel.controller_pass``, or ``observed_pass`` for
  the sampled output-feedback form), timed inside the run with ``time.perf_counter`` around each (an
  instrumented run of its own, so the totals come from an uninstrumented one);
- entering Python: what the binding costs to call a Python output that computes nothing (that block alone, its input
  marked changed before each call);
- the plant alone: the same plant held at rest at home by a constant torque (its gravity there), with the same
  integrator settings (or the same discrete step) and one logger at the loop's log period, per its own evaluations
  or ticks;
- the rest: the run's total less all of the above, i.e. the blocks downstream of the law (the split, the states'
  Integrators or holds, the actuator limit), the integrator's work on the controller's states, Drake's event handling
  and cache invalidation, the loggers, the step monitor.
"""

import os
import sys
import time
from pathlib import Path

import numpy as np
from bench_discrete import holding_torque
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem, OutputPortIndex
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, MatrixGain
from timing import inputs_changed, isolated_context, per_call_us, write_table

from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.models.plant_config import make_loop_plant
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import apply_simulator_config, make_simulator, simulate
from afofc_drake.systems.controller_law import ControllerLaw
from afofc_drake.systems.observed_controller_law import ObservedControllerLaw

OUT = Path(__file__).resolve().parents[1] / "docs" / "results" / "peers" / "tick.md"
DISCRETE = ["sampling.period=0.001", "sampling.plant=discrete"]
CASES = {"ur5-output-feedback, continuous": ("ur5-output-feedback", []),
         "ur5-output-feedback, 1 kHz": ("ur5-output-feedback", DISCRETE),
         "paper-output-feedback, continuous": ("paper-output-feedback", []),
         "paper-output-feedback, 1 kHz": ("paper-output-feedback", DISCRETE)}


class _Parts:
    """Seconds spent in each part of ``ControllerLaw._calc`` over a run, and its calls."""

    def __init__(self):
        self.evals = self.view = self.kernel = 0.0
        self.calls = 0


def _instrumented(parts: _Parts):
    """``ControllerLaw._calc`` (or ``ObservedControllerLaw``'s, the sampled output-feedback form's) timed in parts."""
    def calc(self, context, output):
        start = time.perf_counter()
        observed = isinstance(self, ObservedControllerLaw)
        ports = (self.signals_port,) if observed else (
            self.e_port, self.q_port, self.x_desired_port, self.theta_port, self.theta_s_port)
        signals = tuple(port.Eval(context) for port in ports)
        evaluated = time.perf_counter()
        buffer = output.get_mutable_value()
        viewed = time.perf_counter()
        if observed:  # as ObservedControllerLaw._calc: one compiled call, the observer's step then the law
            self._pass(buffer, *signals, self.observer, self.controller, self.work)
        else:
            self._pass(buffer, *signals, self.controller, self.work)
        parts.evals += evaluated - start
        parts.view += viewed - evaluated
        parts.kernel += time.perf_counter() - viewed
        parts.calls += 1
    return calc


def evaluations(run, scenario) -> int:
    """The derivative evaluations of a continuous run, the ticks of a discrete one."""
    if scenario.sampling.period > 0:
        return round(scenario.duration / scenario.sampling.period)
    return run.metrics.integrator["num_derivative_evaluations"]


def plant_alone(scenario, clock=time.perf_counter) -> tuple[float, int]:
    """(wall [s], evaluations or ticks) of the scenario's plant alone, held at rest at its home posture by a constant
    torque (its gravity there), as the loop steps it."""
    builder = DiagramBuilder()
    h = scenario.sampling.period if scenario.sampling.plant == "discrete" else 0.0
    plant = builder.AddSystem(make_loop_plant(scenario.plant, h, scenario.sampling.discrete_approximation))
    torque = builder.AddSystem(ConstantVectorSource(holding_torque(scenario)))  # at rest at home
    builder.Connect(torque.get_output_port(), plant.get_actuation_input_port())
    LogVectorOutput(plant.get_state_output_port(), builder, publish_period=scenario.log_period)
    simulator = Simulator(builder.Build())
    apply_simulator_config(scenario.simulator, simulator)
    context = simulator.get_mutable_context()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), scenario.home)
    simulator.Initialize()
    start = clock()
    simulator.AdvanceTo(scenario.duration)
    wall = clock() - start
    count = round(scenario.duration / h) if h else simulator.get_integrator().get_num_derivative_evaluations()
    return wall, count


class _Nothing(LeafSystem):
    """One input of ``size``, one output of one number that computes nothing: the cost of entering Python."""

    def __init__(self, size: int):
        super().__init__()
        self.DeclareVectorInputPort("u", size)
        self.DeclareVectorOutputPort("y", 1, lambda context, output: None)


def entering_python_us() -> float:
    system = _Nothing(3)
    context = system.CreateDefaultContext()
    system.get_input_port().FixValue(context, np.zeros(3))
    changed, port = inputs_changed(system, context), system.get_output_port()

    def call():
        changed()
        port.Eval(context)
    return per_call_us(call)


def breakdown(preset: str, sets: list[str], repeat: int) -> dict[str, float]:
    """[us] per evaluation or tick: the run's total and its parts (the module docstring)."""
    scenario = load_scenario(preset, sets)
    simulate(scenario)  # the kernels loaded, the first build's caches warm
    # In rounds, each timing once a round, the best of each kept: a machine whose speed drifts weighs on all alike.
    best, count, parts, (plant_wall, plant_count) = np.inf, None, None, (np.inf, 1)
    originals = {law: law._calc for law in (ControllerLaw, ObservedControllerLaw)}
    for _ in range(repeat):
        run = simulate(scenario)
        if run.wall_time_s < best:
            best, count = run.wall_time_s, evaluations(run, scenario)
        timed = _Parts()
        for law in originals:
            law._calc = _instrumented(timed)
        try:
            simulate(scenario)
        finally:
            for law, calc in originals.items():
                law._calc = calc
        if parts is None or timed.evals + timed.view + timed.kernel < parts.evals + parts.view + parts.kernel:
            parts = timed
        plant = plant_alone(scenario)
        if plant[0] / plant[1] < plant_wall / plant_count:
            plant_wall, plant_count = plant
    us = 1e6 / count
    row = {"total": best * us, "law's input Evals": parts.evals * us, "compiled call": parts.kernel * us,
           "output view": parts.view * us, "entering Python": entering_python_us() * parts.calls / count,
           "the plant alone": plant_wall / plant_count * 1e6}
    row["the rest"] = row["total"] - sum(v for k, v in row.items() if k != "total")
    row["count"] = count
    return row


PANDA = "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}"
XARM7 = "plant=!UrdfArm {file: xarm_description/urdf/xarm7.urdf}"
ARMS = {"paper arm (2 joints, 625 rules)": ("paper-output-feedback", DISCRETE),
        "UR5 (6, per joint)": ("ur5-output-feedback", DISCRETE),
        "Panda (7, per joint)": ("arm-output-feedback", [PANDA, *DISCRETE]),
        "xArm7 (7, per joint)": ("arm-output-feedback", [XARM7, *DISCRETE])}
BLOCKS_OUT = OUT.with_name("tick_blocks.md")
FLOOR_OUT = OUT.with_name("tick_floor.md")


def _leaves(diagram, prefix=""):
    """(dotted name, leaf system, the indices of its output ports that something reads) of every leaf under
    ``diagram``, depth first (read: connected in its diagram, or exported by it)."""
    read = {(id(system), int(index)) for system, index in diagram.connection_map().values()}
    read |= {(id(system), int(index)) for system, index in
             (diagram.get_output_port_locator(OutputPortIndex(i)) for i in range(diagram.num_output_ports()))}
    for child in diagram.GetSystems():
        name = prefix + child.get_name()
        if hasattr(child, "GetSystems"):
            yield from _leaves(child, name + ".")
        else:
            yield name, child, [i for i in range(child.num_output_ports()) if (id(child), i) in read]


def _changer(system, alone):
    """A callable that marks ``alone``'s inputs (or, with none, its discrete state) changed, as a tick does; None
    where nothing can change (a constant)."""
    fixed = [system.get_input_port(i) for i in range(system.num_input_ports())
             if system.get_input_port(i).HasValue(alone)]
    if fixed:
        return fixed[0].FixValue(alone, fixed[0].Eval(alone)).GetMutableData  # notifies the port's dependents
    if alone.num_discrete_state_groups():
        return alone.get_mutable_discrete_state_vector  # marks the state's dependents out of date
    return None


def cpu_per_call_us(fn, calls: int = 3000, rounds: int = 3) -> float:
    """[us] the least CPU time of this process per call of ``fn()`` over ``rounds`` of ``calls`` calls: on a machine
    shared with other work, CPU time leaves out the time others are scheduled in."""
    fn()
    best = np.inf
    for _ in range(rounds):
        start = time.process_time()
        for _ in range(calls):
            fn()
        best = min(best, (time.process_time() - start) / calls * 1e6)
    return best


def _timed_us(system, alone, work) -> float:
    """[us] ``work()`` after ``alone``'s inputs or state changed (``_changer``); nan where nothing can change."""
    changed = _changer(system, alone)
    if changed is None:
        return float("nan")

    def call():
        changed()
        work()
    return cpu_per_call_us(call)


def _cpu_run_s(scenario) -> float:
    """[s] CPU time of the loop's run alone (``Simulator.AdvanceTo`` over the scenario's duration, as ``simulate``
    makes it, its build excluded)."""
    loop = make_closed_loop_diagram(scenario)
    simulator = make_simulator(loop, scenario)
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(scenario.duration)
    return time.process_time() - start


def python_call_us() -> float:
    """[us] Python's own call into Drake as ``block_costs`` makes it: an input marked changed, then an Eval of a 1 x 1
    MatrixGain (C++, next to nothing to compute)."""
    gain = MatrixGain(np.eye(1))
    context = gain.CreateDefaultContext()
    gain.get_input_port().FixValue(context, np.zeros(1))
    port = gain.get_output_port()
    return _timed_us(gain, context, lambda: port.Eval(context))


def block_costs(preset: str, sets: list[str], at: float = 1.0) -> list[tuple[str, str, int, float, float, str]]:
    """(block, its type, how many of its outputs are read, output [us], event [us], the event's kind) for every leaf
    block of the preset's loop, each timed alone (``isolated_context``) at its state after ``at`` seconds of the run,
    from Python (each figure holds Python's own calls: ``python_call_us``, first row): an evaluation of each output
    something reads, after its inputs (or state) changed; its 1 kHz discrete update
    (``EvalUniquePeriodicDiscreteUpdate``, "update"), or a logger's publish ("publish")."""
    scenario = load_scenario(preset, [*sets, f"duration={at}", f"steady_start={at / 2}"])
    loop = make_closed_loop_diagram(scenario)
    simulator = make_simulator(loop, scenario)
    simulator.AdvanceTo(at)
    root = simulator.get_context()
    rows = [("Python's call (an input changed, an Eval)", "MatrixGain 1 x 1", 1, python_call_us(), float("nan"), "")]
    for name, system, read in _leaves(loop.diagram):
        alone = isolated_context(system, root)
        ports = [system.get_output_port(i) for i in read]
        output = (_timed_us(system, alone, lambda a=alone, p=ports: [port.Eval(a) for port in p]) if ports
                  else float("nan"))
        event, kind = float("nan"), ""
        if alone.num_discrete_state_groups():
            event, kind = (_timed_us(system, alone, lambda s=system, a=alone: s.EvalUniquePeriodicDiscreteUpdate(a)),
                           "update")
        elif type(system).__name__ == "VectorLogSink":
            event, kind = _timed_us(system, alone, lambda s=system, a=alone: s.ForcedPublish(a)), "publish"
        rows.append((name, type(system).__name__, len(ports), output, event, kind))
    return rows


def blocks_main(repeat: int, out: Path) -> int:
    load_start = os.getloadavg()[0]
    table = ["| arm | block | type | outputs read | output [us] | event [us] | event |",
             "|---|---|---|---|---|---|---|"]
    ticks = ["| arm | tick [us] | the plant alone [us/tick] | run of 16 s [s CPU] | real time [x] |",
             "|---|---|---|---|---|"]
    for label, (preset, sets) in ARMS.items():
        best = {}
        for _ in range(repeat):
            for name, kind, read, output, event, what in block_costs(preset, sets):
                old = best.get(name, (kind, read, np.inf, np.inf, what))
                best[name] = (kind, read, np.fmin(old[2], output), np.fmin(old[3], event), what)
        for name, (kind, read, output, event, what) in best.items():
            cells = ["" if not np.isfinite(v) else f"{v:.2f}" for v in (output, event)]
            table.append(f"| {label} | {name} | {kind} | {read} | {cells[0]} | {cells[1]} | {what} |")
        scenario = load_scenario(preset, sets)
        simulate(scenario)  # the kernels loaded, the first build's caches warm
        wall = min(_cpu_run_s(scenario) for _ in range(repeat))
        plant = min(plant_alone(scenario, time.process_time)[0] for _ in range(repeat))
        count = round(scenario.duration / scenario.sampling.period)
        ticks.append(f"| {label} | {wall / count * 1e6:.1f} | {plant / count * 1e6:.1f} | {wall:.2f} | "
                     f"{scenario.duration / wall:.1f} |")
        print(ticks[-1], flush=True)
    note = ("CPU time of this process (the machine is shared: CPU time leaves out the time others are scheduled in). "
            "The tick table: the 16 s run at 1 kHz (its Simulator's AdvanceTo, the build excluded) per tick, and the "
            f"plant alone as the loop steps it (held at home by its gravity torque, one logger), the least of {repeat}"
            " runs. The block table: each block timed alone at its state after 1 s of the run (its inputs fixed to "
            f"their values there), the least over {repeat} rounds, each figure from Python and so holding Python's "
            "own calls into Drake (the first row: an input marked changed and one Eval of a C++ block with next to "
            "nothing to compute): `output`, one Eval of each output the loop reads (`outputs read` of them) after its "
            "inputs (or its state) changed; `event`, its discrete update (every 1 kHz block: once a tick) or its "
            "publish (a logger: `log` once a log period, `torque_log` every tick). `theta_monitor` is read by the "
            "logger only (once a log period). Blank: nothing to time (a constant, or an output no block reads).")
    write_table(out, [*ticks, "", *table, "", note], f"`benchmarks/bench_tick.py --blocks --repeat {repeat}`",
                load_start)
    return 0


FOLD_OUT = OUT.with_name("tick_fold.md")
FOLD_CASES = {"paper arm, continuous": ("paper-output-feedback", []),
              "paper arm, 1 kHz": ("paper-output-feedback", DISCRETE),
              "UR5, continuous": ("ur5-output-feedback", []), "UR5, 1 kHz": ("ur5-output-feedback", DISCRETE),
              "Panda, 1 kHz": ("arm-output-feedback", [PANDA, *DISCRETE]),
              "xArm7, 1 kHz": ("arm-output-feedback", [XARM7, *DISCRETE])}


# The child of ``fold_main``, run with one tree's package first on the path: only calls that every revision has, so
# that it runs the tree's own code (this file's imports need this tree's). One warm-up run, then each case's CPU time
# [s] over its Simulator's AdvanceTo (as ``_cpu_run_s``), printed as one JSON line.
_CHILD = """
import json, sys, time
from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import make_simulator, simulate

def cpu(scenario):
    loop = make_closed_loop_diagram(scenario)
    simulator = make_simulator(loop, scenario)
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(scenario.duration)
    return time.process_time() - start

cases = json.loads(sys.argv[1])
simulate(load_scenario("ur5-output-feedback", ["sampling.period=0.001", "sampling.plant=discrete", "duration=0.1",
                                               "steady_start=0.05"]))
print(json.dumps({label: cpu(load_scenario(preset, sets)) for label, (preset, sets) in cases.items()}), flush=True)
"""


def fold_main(against: str, repeat: int, out: Path) -> int:
    """``FOLD_CASES`` on the tree at ``against`` (a git worktree of it) and on this tree, one process a tree and a
    round, the trees alternating, ``repeat`` rounds, the least CPU time of each case kept: before/after and each
    tree's discrete/continuous ratio."""
    import json
    import shutil
    import subprocess
    import tempfile

    root = Path(__file__).resolve().parents[1]
    load_start = os.getloadavg()[0]
    folder = Path(tempfile.mkdtemp(prefix="bench-tick-fold-"))
    earlier = folder / "tree"
    subprocess.run(["git", "-C", str(root), "worktree", "add", "--detach", str(earlier), against], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    trees = {against: earlier, "this tree": root}
    best = {label: dict.fromkeys(FOLD_CASES, np.inf) for label in trees}
    try:
        for round_ in range(repeat):
            for label in (list(trees) if round_ % 2 == 0 else list(trees)[::-1]):
                env = {**os.environ, "PYTHONPATH": str(trees[label])}
                done = subprocess.run([sys.executable, "-c", _CHILD, json.dumps(FOLD_CASES)], cwd=trees[label],
                                      env=env, check=True, capture_output=True, text=True)
                times = json.loads(done.stdout.strip().splitlines()[-1])
                best[label] = {k: min(best[label][k], v) for k, v in times.items()}
                print(f"round {round_}, {label}: {times}", flush=True)
    finally:
        subprocess.run(["git", "-C", str(root), "worktree", "remove", "--force", str(earlier)], check=False)
        shutil.rmtree(folder, ignore_errors=True)
    before, after = best[against], best["this tree"]
    table = [(f"| run, 16 s | `{against}` [s CPU] | this tree [s CPU] | `{against}` / this tree | "
              "real time, this tree [x] |"),
             "|---|---|---|---|---|"]
    for label in FOLD_CASES:
        table.append(f"| {label} | {before[label]:.3f} | {after[label]:.3f} | {before[label] / after[label]:.2f} | "
                     f"{16.0 / after[label]:.1f} |")
    table += ["", "| arm | 1 kHz / continuous, `" + against + "` | 1 kHz / continuous, this tree | target |",
              "|---|---|---|---|"]
    for arm in ("paper arm", "UR5"):
        ratios = [tree[f"{arm}, 1 kHz"] / tree[f"{arm}, continuous"] for tree in (before, after)]
        table.append(f"| {arm} | {ratios[0]:.2f} | {ratios[1]:.2f} | <= 1.0 |")
    note = ("CPU time of the child process of each tree (the machine is shared: CPU time leaves out the time others "
            "are scheduled in) over each run's Simulator.AdvanceTo, its build excluded; one child a tree a round, the "
            f"trees alternating, the least of {repeat} rounds. 1 kHz: the lagged discrete plant, output feedback.")
    write_table(out, [*table, "", note], f"`benchmarks/bench_tick.py --fold --against {against} --repeat {repeat}`",
                load_start)
    return 0


def floor_main(repeat: int, out: Path) -> int:
    """``FOLD_CASES`` on this tree: each loop's CPU time over its AdvanceTo beside its plant alone's (``plant_alone``,
    in CPU time), the least of ``repeat`` rounds: the share of a run that is the plant's, and the real-time factor
    the loop would reach if its controller cost nothing."""
    load_start = os.getloadavg()[0]
    simulate(load_scenario("ur5-output-feedback", [*DISCRETE, "duration=0.1", "steady_start=0.05"]))  # warm
    scenarios = {label: load_scenario(preset, sets) for label, (preset, sets) in FOLD_CASES.items()}
    loop = dict.fromkeys(FOLD_CASES, np.inf)
    plant = dict.fromkeys(FOLD_CASES, np.inf)
    for _ in range(repeat):
        for label, scenario in scenarios.items():
            loop[label] = min(loop[label], _cpu_run_s(scenario))
            plant[label] = min(plant[label], plant_alone(scenario, clock=time.process_time)[0])
        print({label: (round(loop[label], 3), round(plant[label], 3)) for label in FOLD_CASES}, flush=True)
    table = [("| run, 16 s | the loop [s CPU] | its plant alone [s CPU] | the plant's share | real time, the loop [x] "
              "| real time, the plant alone [x] |"), "|---|---|---|---|---|---|"]
    for label in FOLD_CASES:
        table.append(f"| {label} | {loop[label]:.3f} | {plant[label]:.3f} | {plant[label] / loop[label]:.0%} | "
                     f"{16.0 / loop[label]:.1f} | {16.0 / plant[label]:.1f} |")
    table += ["", "| arm | the 1 kHz plant alone / the continuous loop | the 1 kHz loop / the continuous loop |",
              "|---|---|---|"]
    for arm in ("paper arm", "UR5"):
        continuous = loop[f"{arm}, continuous"]
        table.append(f"| {arm} | {plant[f'{arm}, 1 kHz'] / continuous:.2f} | "
                     f"{loop[f'{arm}, 1 kHz'] / continuous:.2f} |")
    note = ("CPU time over each run's Simulator.AdvanceTo, its build excluded, the least of "
            f"{repeat} rounds. The plant alone: the same plant, held at rest at home by its gravity torque, with the "
            "same integrator settings or discrete step and one logger at the loop's log period (``plant_alone``).")
    write_table(out, [*table, "", note], f"`benchmarks/bench_tick.py --floor --repeat {repeat}`", load_start)
    return 0


def main(argv: list[str]) -> int:
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
    if "--floor" in argv:
        return floor_main(repeat, Path(argv[argv.index("--out") + 1]) if "--out" in argv else FLOOR_OUT)
    if "--fold" in argv:
        against = argv[argv.index("--against") + 1] if "--against" in argv else "809cfd2"
        return fold_main(against, repeat, Path(argv[argv.index("--out") + 1]) if "--out" in argv else FOLD_OUT)
    if "--blocks" in argv:
        return blocks_main(repeat, Path(argv[argv.index("--out") + 1]) if "--out" in argv else BLOCKS_OUT)
    out = Path(argv[argv.index("--out") + 1]) if "--out" in argv else OUT
    duration = argv[argv.index("--duration") + 1] if "--duration" in argv else None
    short = [] if duration is None else [f"duration={duration}", f"steady_start={float(duration) / 2}"]
    load_start = os.getloadavg()[0]
    columns = ["total", "law's input Evals", "output view", "compiled call", "entering Python", "the plant alone",
               "the rest"]
    table = ["| run | per | " + " | ".join(columns) + " |", "|---|---|" + "---|" * len(columns)]
    for label, (preset, sets) in CASES.items():
        row = breakdown(preset, [*sets, *short], repeat)
        per = f"tick ({row['count']})" if sets else f"evaluation ({row['count']})"
        cells = [f"{row[c]:.1f}" for c in columns]
        table.append(f"| {label} | {per} | " + " | ".join(cells) + " |")
        print(table[-1], flush=True)
    command = f"`benchmarks/bench_tick.py --repeat {repeat}`" + (f" `--duration {duration}`" if duration else "")
    note = (f"Microseconds per derivative evaluation (continuous) or per tick (1 kHz); in {repeat} rounds (a run, an "
            "instrumented run, the plant alone), the best of each.")
    write_table(out, [*table, "", note], command, load_start)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
