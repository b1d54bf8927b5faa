"""Timing helper shared by the benchmarks (run them as scripts: this folder is then on sys.path)."""

import os
import time
from pathlib import Path


def per_call_us(fn, min_time: float = 0.3) -> float:
    """Mean wall time of ``fn()`` [us] over as many calls as fit in ``min_time`` seconds (after one warm-up)."""
    fn()
    calls, start = 0, time.perf_counter()
    while time.perf_counter() - start < min_time:
        fn()
        calls += 1
    return (time.perf_counter() - start) / calls * 1e6


def isolated_context(system, root_context):
    """A context of ``system`` alone: its time, state and parameters from the loop's ``root_context`` and
    every connected input fixed to its value there (the plant has unconnected optional ports)."""
    inside = system.GetMyContextFromRoot(root_context)
    alone = system.CreateDefaultContext()
    alone.SetTimeStateAndParametersFrom(inside)
    for i in range(system.num_input_ports()):
        port = system.get_input_port(i)
        if port.HasValue(inside):
            port.FixValue(alone, port.Eval(inside))
    return alone


def inputs_changed(system, context):
    """A callable that tells ``context`` (of ``system`` alone, inputs fixed) that its first input port's value changed,
    without copying it: a block with no state of its own (``controller_law``) then recomputes its outputs at the
    next Eval, as it does at each evaluation of the loop, where its inputs move."""
    port = system.get_input_port(0)
    fixed = port.FixValue(context, port.Eval(context))
    return fixed.GetMutableData  # notifies the port's dependents (Drake's FixedInputPortValue::GetMutableData)


def write_table(out: Path, table: list[str], command: str, load_start: float) -> None:
    """Write a benchmark's markdown ``table`` to ``out`` with a closing line naming the ``command``, the cores and the
    load average at the start and at the end (the machines here are shared: a figure comes with its load)."""
    closing = (f"{command}, on {os.cpu_count()} cores; load average {load_start:.1f} at the start, "
               f"{os.getloadavg()[0]:.1f} at the end.")
    table = [*table, "", closing]
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(table) + "\n")
    print(f"wrote {out}")
