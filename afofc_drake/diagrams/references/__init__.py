"""The reference's variants: ``reference:`` in a scenario is one of them, each a config dataclass in the file of
its builder (YAML tag = class name), as ``plant:`` and ``controller:`` are.

- ``!SquareWave`` (``square_wave.py``): the paper's square wave through a critically damped filter (the default:
  an untagged mapping is a square wave, so every preset and saved scenario loads as before);
- ``!Sines`` (``sines.py``): a sum of sines per joint, in closed form;
- ``!Waypoints`` (``waypoints.py``): joint knots, minimum-jerk moves or a C2 cubic;
- ``!JointTrajectory`` (``joint_trajectory.py``): a CSV file of joint positions, through a C2 spline;
- ``!TaskSpace`` (``task_space.py``): a frame's path, through inverse kinematics, then a C2 spline.

One builder ``add_reference`` gives the loop its ports (``common.ReferencePorts``); each variant also gives, as
plain functions, what other parts size from: ``reference_start`` (q_d(0), the home: the arm starts at rest
there), ``reference_envelope`` (per joint q range, peak |q_d'|, peak |q_d''|) and ``reference_period`` (the
studies' per-period checks: the square wave's period, the slowest sine's, or the task's duration).
"""

import typing

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.references.common import PLANTS, Envelope, KeyedCache, ReferencePorts
from afofc_drake.diagrams.references.joint_trajectory import (
    JointTrajectory,
    add_joint_trajectory,
    joint_trajectory_envelope,
    joint_trajectory_period,
    joint_trajectory_start,
)
from afofc_drake.diagrams.references.sines import (
    SineComponent,
    Sines,
    add_sines,
    sines_envelope,
    sines_period,
    sines_start,
)
from afofc_drake.diagrams.references.square_wave import (
    SquareWave,
    add_square_wave,
    square_wave_envelope,
    square_wave_period,
    square_wave_start,
)
from afofc_drake.diagrams.references.task_space import (
    TaskSpace,
    add_task_space,
    task_space_envelope,
    task_space_period,
    task_space_solution,
    task_space_start,
)
from afofc_drake.diagrams.references.waypoints import (
    Waypoints,
    add_waypoints,
    waypoints_envelope,
    waypoints_period,
    waypoints_start,
)
from afofc_drake.validation import CheckContext, InputError

ReferenceConfig = typing.Union[SquareWave, Sines, Waypoints, JointTrajectory, TaskSpace]  # noqa: UP007 (pydrake's YAML)

# variant -> (builder, start, envelope, period)
VARIANTS = {
    SquareWave: (add_square_wave, square_wave_start, square_wave_envelope, square_wave_period),
    Sines: (add_sines, sines_start, sines_envelope, sines_period),
    Waypoints: (add_waypoints, waypoints_start, waypoints_envelope, waypoints_period),
    JointTrajectory: (add_joint_trajectory, joint_trajectory_start, joint_trajectory_envelope,
                      joint_trajectory_period),
    TaskSpace: (add_task_space, task_space_start, task_space_envelope, task_space_period),
}


def reference_name(config: ReferenceConfig) -> str:
    """The variant's YAML tag: ``!SquareWave``, ``!Sines``, ..."""
    return f"!{type(config).__name__}"


def add_reference(*, config: ReferenceConfig, builder: DiagramBuilder, num_joints: int, sample_period: float = 0.0,
                  read_before_update: bool = False, log_period: float = 0.0, plant_config=None) -> ReferencePorts:
    """The blocks of ``config``'s variant ("reference", and what it needs), a validated config. ``sample_period``
    > 0: the controller's tick; ``read_before_update``: a discrete plant reads the tick's values before the
    tick's updates; ``log_period``: the loggers' (the square wave adds its closed form where they log between
    ticks); ``plant_config``: the arm (for a file's joint names and the task space's inverse kinematics)."""
    return VARIANTS[type(config)][0](config=config, builder=builder, num_joints=num_joints,
                                     sample_period=sample_period, read_before_update=read_before_update,
                                     log_period=log_period, plant_config=plant_config)


def reference_start(config: ReferenceConfig, plant_config=None) -> np.ndarray:
    """[rad] q_d(0): the home posture, where the arm starts at rest."""
    return np.asarray(VARIANTS[type(config)][1](config, plant_config), dtype=float)


def reference_envelope(config: ReferenceConfig, plant_config=None) -> Envelope:
    """Per joint: the range of q_d, and the peaks of |q_d'| and |q_d''| (bounds for the square wave and the sines,
    sampled at 2 ms for a spline)."""
    return VARIANTS[type(config)][2](config, plant_config)


def reference_centre(config: ReferenceConfig, plant_config=None) -> np.ndarray:
    """[rad] the posture the task swings about, where a controller sized at one posture is sized: the offset of a
    square wave (where it starts) or of sines (the middle of their range; they start at its edge), else the start.
    A spline's middle of range, or its time-mean, tracked the Panda's hand circle and the UR5's pick-and-place
    closer but the Panda's waypoints worse (docs: smooth torque, a smooth task), so a spline keeps its start."""
    if isinstance(config, (SquareWave, Sines)):
        return np.asarray(config.offset, dtype=float)
    return reference_start(config, plant_config)


def reference_period(config: ReferenceConfig, plant_config=None) -> float:
    """[s] the reference's natural period, for the studies' per-period checks."""
    return float(VARIANTS[type(config)][3](config, plant_config))


def validate_reference(config: ReferenceConfig, context: CheckContext) -> None:
    """The slot's check: a variant, then its own ``validate(context)`` (its fields, and with ``context.plant`` what
    it needs of the arm: its files, its frame, the points' reach and the joint limits). InputError naming the first
    bad field."""
    if not isinstance(config, typing.get_args(ReferenceConfig)):
        raise InputError(f"{context.prefix} must be one of {', '.join('!' + v.__name__ for v in VARIANTS)}, got "
                         f"{type(config).__name__}")
    config.validate(context)


def reference_caches() -> list[KeyedCache]:
    """Every cache the references keep in a process (``models.keyed_cache.KeyedCache``): the arms' plants, the joint
    files' knots, the paths' IK, the waypoints' trajectories. A study's worker reports their ``stats``; a test clears
    them."""
    from afofc_drake.diagrams.references.joint_trajectory import KNOTS
    from afofc_drake.diagrams.references.task_space import SOLUTIONS
    from afofc_drake.diagrams.references.waypoints import TRAJECTORIES

    return [PLANTS, KNOTS, SOLUTIONS, TRAJECTORIES]


__all__ = [
    "VARIANTS",
    "Envelope",
    "JointTrajectory",
    "KeyedCache",
    "ReferenceConfig",
    "ReferencePorts",
    "SineComponent",
    "Sines",
    "SquareWave",
    "TaskSpace",
    "Waypoints",
    "add_reference",
    "reference_caches",
    "reference_centre",
    "reference_envelope",
    "reference_name",
    "reference_period",
    "reference_start",
    "task_space_solution",
    "validate_reference",
]
