"""The named concatenation and split blocks, shared by every part of the loop that joins signals or takes parts of
one: Drake's ``Selector`` (C++), whose output depends on its inputs alone."""

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Selector, SelectorParams


def add_concatenation(*, builder: DiagramBuilder, name: str, sizes: list[int]):
    """A named concatenation of inputs ``u0``, ``u1``, ... of the given sizes into ``y``: Drake's ``Selector`` (C++).

    Not Drake's ``Multiplexer``, whose output depends on time: in the sampled loop, where every signal is
    held between ticks, that would make the Python blocks downstream recompute at every integrator stage.
    The Selector's output depends on its inputs alone, so they stay cached from one tick to the next."""
    params = SelectorParams()
    params.inputs = [SelectorParams.InputPortParams(name=f"u{i}", size=size) for i, size in enumerate(sizes)]
    params.outputs = [SelectorParams.OutputPortParams(name="y", selections=[
        SelectorParams.OutputSelection(input_port_index=i, input_offset=k) for i, size in enumerate(sizes)
        for k in range(size)])]
    return builder.AddNamedSystem(name, Selector(params))


def add_split(*, builder: DiagramBuilder, name: str, sizes: list[int], at: int = 0, size: int | None = None):
    """A named split of its one input ``u`` (``size`` entries, default at + sum(sizes)) into outputs ``y0``, ``y1``,
    ... of ``sizes``, in order from entry ``at``: Drake's ``Selector`` (C++).

    Not Drake's ``Demultiplexer``, whose outputs depend on time: in a sampled loop each tick's time step would reach,
    through the torque, every entry of the plant that depends on its input, a second sweep of Drake's cache
    invalidation a tick."""
    params = SelectorParams()
    params.inputs = [SelectorParams.InputPortParams(name="u", size=size or at + sum(sizes))]
    starts = at + np.cumsum([0, *sizes])
    params.outputs = [SelectorParams.OutputPortParams(name=f"y{i}", selections=[
        SelectorParams.OutputSelection(input_port_index=0, input_offset=int(k)) for k in range(start, start + width)])
        for i, (start, width) in enumerate(zip(starts, sizes))]
    return builder.AddNamedSystem(name, Selector(params))
