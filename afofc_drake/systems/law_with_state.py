"""The wiring both adaptive blocks share: a Python law whose one output carries the block's output and its
state's rate (or next state), and that state held by a C++ primitive."""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, InputPort, OutputPort
from pydrake.systems.primitives import Demultiplexer, Integrator, ZeroOrderHold


def add_law_with_state(*, builder: DiagramBuilder, law_output: OutputPort, output_size: int, state_input: InputPort,
                       initial, sample_period: float, state_name: str) -> tuple[OutputPort, OutputPort, dict]:
    """Blocks ``split`` (Demultiplexer: the output, then the rate or next state) and ``state_name``: an
    ``Integrator`` of the rate starting at ``initial`` (``sample_period`` = 0), or a ``ZeroOrderHold`` that
    samples the next state every ``sample_period`` [s]. The state feeds back into ``state_input``.

    Returns (the output port, the state port, the holds' initial values: name -> value, for
    ``set_held_values``; a ZeroOrderHold takes its initial value from the context, Drake's default being zero)."""
    initial = np.asarray(initial, dtype=float).reshape(-1)
    split = builder.AddNamedSystem("split", Demultiplexer([output_size, initial.size]))
    if sample_period > 0:
        state = builder.AddNamedSystem(state_name, ZeroOrderHold(sample_period, initial.size))
        held = {state_name: initial}
    else:
        state = builder.AddNamedSystem(state_name, Integrator(initial.size))
        state.set_default_integral_value(initial)
        held = {}
    builder.Connect(law_output, split.get_input_port())
    builder.Connect(split.get_output_port(1), state.get_input_port())
    builder.Connect(state.get_output_port(), state_input)
    return split.get_output_port(0), state.get_output_port(), held


def set_held_values(diagram: Diagram, held: dict, root_context) -> None:
    """Set each ZeroOrderHold of ``diagram`` named in ``held`` (name -> value) to its value in ``root_context``
    (a context of ``diagram``, or of a diagram holding it)."""
    for name, value in held.items():
        hold = diagram.GetSubsystemByName(name)
        hold.SetVectorState(hold.GetMyMutableContextFromRoot(root_context), value)
