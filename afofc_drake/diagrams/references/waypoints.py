"""``!Waypoints``: joint-space knots q_k at times t_k, at rest at the first and the last.

- ``shape: minimum_jerk``: a minimum-jerk move between each pair of knots, q_k + (q_k+1 - q_k)(10 s^3 - 15 s^4
  + 6 s^5), s = (t - t_k) / (t_k+1 - t_k): at rest (q_d' = q_d'' = 0) at every knot, a point-to-point task;
- ``shape: cubic``: the C2 cubic spline through the knots (Drake's ``PiecewisePolynomial``), at rest at the
  first and the last knot only.

Held at rest at the last knot after t_K. The natural period is the task's duration t_K (t_1 = 0).
"""

import dataclasses

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from afofc_drake.diagrams.references.common import (
    KeyedCache,
    check_knot_times,
    check_within_limits,
    clamped_spline,
    with_rest_after,
)
from afofc_drake.diagrams.references.trajectory_source import add_spline, spline_start, task_envelope
from afofc_drake.validation import CheckContext, InputError, require_finite

SHAPES = ("minimum_jerk", "cubic")


@dataclasses.dataclass
class Waypoints:
    """Joint-space knots q_k at times t_k, at rest at the first and the last (minimum-jerk moves or a cubic)."""

    q: list[list[float]] = dataclasses.field(default_factory=list)  # [rad] one row per knot, one entry per joint
    t: list[float] = dataclasses.field(default_factory=list)  # [s] one per knot, increasing from 0
    shape: str = "minimum_jerk"  # or "cubic"

    PER_JOINT = ()

    def validate(self, context: CheckContext) -> None:
        """Its knots (with ``context.num_joints``: one entry per joint), then (with ``context.plant``) the joint
        limits."""
        prefix, num_joints = context.prefix, context.num_joints
        t = check_knot_times(f"{prefix}.t", self.t)
        if t[0] != 0:
            raise InputError(f"{prefix}.t must start at 0 (the arm starts at rest at the first knot), got {t[0]:g}")
        if self.shape not in SHAPES:
            raise InputError(f"{prefix}.shape must be one of {SHAPES}, got {self.shape!r}")
        if len(self.q) != t.size:
            raise InputError(f"{prefix}.q must hold one knot per time ({t.size}), got {len(self.q)}")
        for k, row in enumerate(self.q):
            require_finite(f"{prefix}.q[{k}]", row)
            if num_joints is not None and len(row) != num_joints:
                raise InputError(f"{prefix}.q[{k}] must have {num_joints} entries (one per joint), got {len(row)}")
        if context.plant is not None:
            check_within_limits(prefix, context.plant, self.q, waypoints_envelope(self))


def minimum_jerk(t, q) -> PiecewisePolynomial:
    """The minimum-jerk quintic between each pair of knots, at rest at each: each segment is the degree-5
    Lagrange polynomial through six of its own samples (exact: a quintic through six points is unique)."""
    t, q = np.asarray(t, dtype=float), np.asarray(q, dtype=float)
    s = np.linspace(0.0, 1.0, 6)
    shape = 10 * s**3 - 15 * s**4 + 6 * s**5
    trajectory = None
    for k in range(len(t) - 1):
        times = t[k] + s * (t[k + 1] - t[k])
        samples = q[k][:, None] + (q[k + 1] - q[k])[:, None] * shape[None, :]
        segment = PiecewisePolynomial.LagrangeInterpolatingPolynomial(times, samples)
        if trajectory is None:
            trajectory = segment
        else:
            trajectory.ConcatenateInTime(segment)
    return with_rest_after(trajectory)


TRAJECTORIES = KeyedCache("waypoints")  # a Waypoints' text -> its PiecewisePolynomial


def waypoints_trajectory(config: Waypoints) -> PiecewisePolynomial:
    return TRAJECTORIES.get(repr(config), lambda: minimum_jerk(config.t, config.q) if config.shape == "minimum_jerk"
                            else clamped_spline(config.t, config.q))


def add_waypoints(*, config: Waypoints, **kwargs):
    return add_spline(trajectory=waypoints_trajectory(config), **kwargs)


def waypoints_start(config: Waypoints, plant_config=None) -> np.ndarray:
    return spline_start(waypoints_trajectory(config))


def waypoints_envelope(config: Waypoints, plant_config=None):
    return task_envelope(waypoints_trajectory(config), float(config.t[-1]))


def waypoints_period(config: Waypoints, plant_config=None) -> float:
    """[s] the task's duration, t_K."""
    return float(config.t[-1])
