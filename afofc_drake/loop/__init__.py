"""A scenario's closed loop: the parts of ``afofc_drake.diagrams`` assembled into one named Drake Diagram with its
loggers (``ClosedLoop``), for the state-feedback (Theorem 1) or output-feedback (Theorem 2) loop."""

from afofc_drake.loop.closed_loop import (
    LOGGED_SIGNALS,
    ClosedLoop,
    make_closed_loop_diagram,
    make_output_feedback_diagram,
    make_state_feedback_diagram,
)

__all__ = ["LOGGED_SIGNALS", "ClosedLoop", "make_closed_loop_diagram", "make_output_feedback_diagram",
           "make_state_feedback_diagram"]
