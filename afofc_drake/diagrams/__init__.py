"""Diagram builders: a scenario in, a named Diagram and its loggers out."""

from afofc_drake.diagrams.closed_loop import (
                                              ClosedLoop,
                                              make_closed_loop_diagram,
                                              make_output_feedback_diagram,
                                              make_state_feedback_diagram,
)

__all__ = ["ClosedLoop", "make_closed_loop_diagram", "make_output_feedback_diagram", "make_state_feedback_diagram"]
