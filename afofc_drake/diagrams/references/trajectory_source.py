"""The builder and the sizing functions of every variant that is a spline of joint knots (``!Waypoints``,
``!JointTrajectory``, ``!TaskSpace``): Drake's ``TrajectorySource`` of the spline and its two derivatives."""

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from afofc_drake.diagrams.references.common import Envelope, ReferencePorts, add_time_based, spline_envelope


def add_spline(*, trajectory: PiecewisePolynomial, builder: DiagramBuilder, num_joints: int,
               sample_period: float = 0.0, read_before_update: bool = False, **_) -> ReferencePorts:
    """(q_d, q_d', q_d'') from ``TrajectorySource(trajectory, output_derivative_order=2)``: exact at any time."""
    source = TrajectorySource(trajectory, output_derivative_order=2)
    return add_time_based(source=source, builder=builder, num_joints=num_joints, sample_period=sample_period,
                          read_before_update=read_before_update)


def spline_start(trajectory: PiecewisePolynomial) -> np.ndarray:
    return trajectory.value(trajectory.start_time())[:, 0]


def task_envelope(trajectory: PiecewisePolynomial, end: float) -> Envelope:
    return spline_envelope(trajectory, end)
