"""One named concatenation block, shared by every part of the loop that joins signals."""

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
