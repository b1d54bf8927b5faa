"""The wiring the adaptive blocks share: a state held by a C++ primitive (``add_state_hold``, which the fused controller
uses too), fed by a Python law whose one output carries the block's output and the state's rate (or next state)."""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, InputPort, OutputPort, System
from pydrake.systems.primitives import Demultiplexer, Integrator, ZeroOrderHold


def add_state_hold(*, builder: DiagramBuilder, name: str, initial, sample_period: float) -> tuple[System, dict]:
    """Block ``name`` holding a state that starts at ``initial``: an ``Integrator`` of its input (the rate) for
    ``sample_period`` = 0, or a ``ZeroOrderHold`` that samples its input (the next value) every ``sample_period`` [s].

    Returns (the block, the holds' initial values: name -> value, for ``set_held_values``; a ZeroOrderHold takes its
    initial value from the context, Drake's default being zero)."""
    initial = np.asarray(initial, dtype=float).reshape(-1)
    if sample_period > 0:
        return builder.AddNamedSystem(name, ZeroOrderHold(sample_period, initial.size)), {name: initial}
    state = builder.AddNamedSystem(name, Integrator(initial.size))
    state.set_default_integral_value(initial)
    return state, {}


def add_law_with_state(*, builder: DiagramBuilder, law_output: OutputPort, output_size: int, state_input: InputPort,
                       initial, sample_period: float, state_name: str) -> tuple[OutputPort, OutputPort, dict]:
    """Blocks ``split`` (Demultiplexer: the output, then the rate or next state) and ``state_name``
    (``add_state_hold``). The state feeds back into ``state_input``.

    Returns (the output port, the state port, the holds' initial values, as ``add_state_hold``'s)."""
    initial = np.asarray(initial, dtype=float).reshape(-1)
    split = builder.AddNamedSystem("split", Demultiplexer([output_size, initial.size]))
    state, held = add_state_hold(builder=builder, name=state_name, initial=initial, sample_period=sample_period)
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
