"""Diagram builders: a scenario in, a named Diagram and its loggers out (``ClosedLoop``).

Each part has its own builder and config slice: ``plant.py``, ``sensing.py``, ``actuation.py``, and the
controller slot in ``controllers/`` (the contract, the table of occupants, one file per occupant).
"""

from afofc_drake.diagrams.closed_loop import (
    ClosedLoop,
    make_closed_loop_diagram,
    make_output_feedback_diagram,
    make_state_feedback_diagram,
    validate_loop,
)

__all__ = ["ClosedLoop", "make_closed_loop_diagram", "make_output_feedback_diagram", "make_state_feedback_diagram",
           "validate_loop"]
