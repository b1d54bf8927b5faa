"""Initial values of the ZeroOrderHolds a loop holds its sampled signals in (the encoder's, the state-feedback
velocity's): Drake's ZeroOrderHold takes its initial value from the context, whose default is zero. (The adaptive
laws hold their parameters as their own state, from their initial values.)"""

from pydrake.systems.framework import Diagram


def set_held_values(diagram: Diagram, held: dict, root_context) -> None:
    """Set each ZeroOrderHold of ``diagram`` named in ``held`` (name -> value) to its value in ``root_context``
    (a context of ``diagram``, or of a diagram holding it)."""
    for name, value in held.items():
        hold = diagram.GetSubsystemByName(name)
        hold.SetVectorState(hold.GetMyMutableContextFromRoot(root_context), value)
