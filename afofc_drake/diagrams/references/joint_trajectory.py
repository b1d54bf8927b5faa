"""``!JointTrajectory``: a trajectory from a CSV file (a planner's output, a robot's log), resampled through the C2
cubic spline of its rows, so q_d' and q_d'' are the derivatives of q_d.

The file has a header, a time column ``t`` [s] (increasing; shifted so that its first row is at t = 0) and one
column per joint [rad], named by the arm's joint names or ``q1..qn`` (other columns are ignored). The spline
is at rest at the first and the last row (the arm starts at rest at the first row) and holds the last row after.
The natural period is the file's duration. A relative path is read from the scenario file's folder, then from
the working folder; a run's folder holds a copy (``reference.csv``).
"""

import dataclasses
from pathlib import Path

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from afofc_drake.diagrams.references.common import (
    KeyedCache,
    check_within_limits,
    clamped_spline,
    joint_columns,
    read_csv,
)
from afofc_drake.diagrams.references.trajectory_source import add_spline, spline_start, task_envelope
from afofc_drake.models.plant_config import plant_num_joints
from afofc_drake.validation import CheckContext, InputError


@dataclasses.dataclass
class JointTrajectory:
    """A joint trajectory from a CSV file (t and a column a joint), splined through its rows."""

    file: str = ""  # CSV: a header, column t [s], one column per joint [rad] (the arm's joint names or q1..qn)

    PER_JOINT = ()

    def validate(self, context: CheckContext) -> None:
        """A file named, then (with ``context.plant``) its columns and the joint limits."""
        prefix = context.prefix
        if not self.file:
            raise InputError(f"{prefix}.file must name a CSV file (columns t, then one per joint)")
        if context.plant is not None:
            q = _knots(self, context.plant, prefix)[1]
            check_within_limits(prefix, context.plant, q, joint_trajectory_envelope(self, context.plant))


KNOTS = KeyedCache("knots")  # (file, its mtime, plant config) -> a joint CSV's (t, q, spline)


def _read(file: str, plant_config, prefix: str):
    n = plant_num_joints(plant_config)
    t, q = read_csv(prefix, file, joint_columns(prefix, file, plant_config, n))
    t = t - t[0]
    return t, q, clamped_spline(t, q)


def _knots(config: JointTrajectory, plant_config, prefix: str = "reference") -> tuple[np.ndarray, np.ndarray,
                                                                                        PiecewisePolynomial]:
    path = Path(config.file)
    if not path.is_file():
        raise InputError(f"{prefix}.file {config.file!r}: no such file")
    key = (config.file, path.stat().st_mtime, repr(plant_config))  # the file's text as it is now, on this arm
    return KNOTS.get(key, lambda: _read(config.file, plant_config, prefix))


def joint_trajectory_spline(config: JointTrajectory, plant_config) -> PiecewisePolynomial:
    return _knots(config, plant_config)[2]


def add_joint_trajectory(*, config: JointTrajectory, plant_config, **kwargs):
    return add_spline(trajectory=joint_trajectory_spline(config, plant_config), **kwargs)


def joint_trajectory_start(config: JointTrajectory, plant_config) -> np.ndarray:
    return spline_start(joint_trajectory_spline(config, plant_config))


def joint_trajectory_envelope(config: JointTrajectory, plant_config):
    t = _knots(config, plant_config)[0]
    return task_envelope(joint_trajectory_spline(config, plant_config), float(t[-1]))


def joint_trajectory_period(config: JointTrajectory, plant_config) -> float:
    """[s] the file's duration."""
    return float(_knots(config, plant_config)[0][-1])
