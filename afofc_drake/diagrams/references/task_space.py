"""``!TaskSpace``: a path of a frame of the arm (e.g. ``panda_hand``), solved to joint knots by Drake's
``InverseKinematics`` on the loop's plant (``models.inverse_kinematics.solve_path``), then splined as a
``!JointTrajectory`` is.

Each point [m] (in the world) is one knot at its time t [s] (increasing from 0): solved within the joint
limits with a posture cost toward ``posture`` (the redundant joints of a 7-joint arm stay near it), seeded
from the last knot (the first from ``posture``). ``orientation: hold`` keeps the frame's orientation of the
first knot along the path; ``free`` leaves it to the solver. The arm starts at rest at the first knot's
solution; the joint spline and the target path (the C2 spline of the points, the path the frame error is
measured against) are at rest at the first and the last point. The natural period is the task's duration.
"""

import dataclasses
from pathlib import Path

import numpy as np
from pydrake.multibody.tree import FrameIndex
from pydrake.trajectories import PiecewisePolynomial

from afofc_drake.diagrams.references.common import (
    KeyedCache,
    check_knot_times,
    check_within_limits,
    clamped_spline,
    loop_plant,
    read_csv,
)
from afofc_drake.diagrams.references.trajectory_source import add_spline, spline_start, task_envelope
from afofc_drake.models.inverse_kinematics import arm_limits, solve_path
from afofc_drake.validation import CheckContext, InputError, require_finite

ORIENTATIONS = ("free", "hold")
REACH_TOLERANCE = 1e-4  # [m] a knot whose IK solution leaves more than this to its point cannot be reached


@dataclasses.dataclass
class TaskSpace:
    """A path of a frame of the arm through points in the world, turned into joint knots by Drake's IK."""

    frame: str = ""  # a frame of the arm, e.g. panda_hand
    points: list[list[float]] = dataclasses.field(default_factory=list)  # [m] (x, y, z) in the world, one per knot
    file: str = ""  # instead of points and t: a CSV with columns t [s], x, y, z [m]
    t: list[float] = dataclasses.field(default_factory=list)  # [s] one per point, increasing from 0
    orientation: str = "free"  # or "hold": the frame keeps the first knot's orientation
    posture: list[float] = dataclasses.field(default_factory=list)  # [rad] the IK's seed and posture; [] = 0 in limits

    PER_JOINT = ()

    def validate(self, context: CheckContext) -> None:
        """Its fields, then (with ``context.plant``) the frame, the points' reach and the joint limits."""
        prefix, num_joints = context.prefix, context.num_joints
        if not self.frame:
            raise InputError(f"{prefix}.frame must name a frame of the arm (e.g. panda_hand)")
        if self.orientation not in ORIENTATIONS:
            raise InputError(f"{prefix}.orientation must be one of {ORIENTATIONS}, got {self.orientation!r}")
        if bool(self.file) == bool(self.points):
            raise InputError(f"{prefix}: give either points (with t) or file, got "
                             f"{'both' if self.file else 'neither'}")
        if self.points:
            for k, point in enumerate(self.points):
                if len(point) != 3:
                    raise InputError(f"{prefix}.points[{k}] must be (x, y, z) [m], got {len(point)} entries")
                require_finite(f"{prefix}.points[{k}]", point)
            t = check_knot_times(f"{prefix}.t", self.t)
            if t.size != len(self.points):
                raise InputError(f"{prefix}.t must hold one time per point ({len(self.points)}), got {t.size}")
        elif self.t:
            raise InputError(f"{prefix}.t is read from the file's column t; leave it out with file")
        if self.points and self.t[0] != 0:
            raise InputError(f"{prefix}.t must start at 0 (the arm starts at rest at the first point), got {self.t[0]:g}")
        if self.posture and num_joints is not None and len(self.posture) != num_joints:
            raise InputError(f"{prefix}.posture must have {num_joints} entries (one per joint), got {len(self.posture)}")
        if context.plant is not None:
            self._check_plant(context.plant, prefix)

    def _check_plant(self, plant_config, prefix: str) -> None:
        solved = task_space_solution(self, plant_config, prefix)
        check_within_limits(prefix, plant_config, solved.q, task_space_envelope(self, plant_config))


@dataclasses.dataclass
class TaskSolution:
    t: np.ndarray  # (K) [s]
    points: np.ndarray  # (K, 3) [m] the frame's target points
    q: np.ndarray  # (K, n) [rad] the IK's joint knots
    residual: np.ndarray  # (K) [m] each knot's distance left to its point
    joints: PiecewisePolynomial  # the joint spline (what the loop tracks)
    target: PiecewisePolynomial  # the C2 spline of the points (what the frame error is measured against)


def task_points(config: TaskSpace, prefix: str = "reference") -> tuple[np.ndarray, np.ndarray]:
    """(t (K) [s], points (K, 3) [m]): the fields, or the file's columns t, x, y, z (t shifted to start at 0)."""
    if config.points:
        return np.asarray(config.t, dtype=float), np.asarray(config.points, dtype=float)

    def xyz(header):
        if not all(c in header for c in ("x", "y", "z")):
            raise InputError(f"{prefix}.file {config.file!r}: needs columns t, x, y, z, got {header}")
        return ["x", "y", "z"]
    t, points = read_csv(prefix, config.file, xyz)
    return t - t[0], points


def task_posture(config: TaskSpace, plant_config) -> np.ndarray:
    """[rad] the IK's seed and posture target: ``posture``, or the zero posture moved into the joint limits."""
    if config.posture:
        return np.asarray(config.posture, dtype=float)
    lower, upper, _ = arm_limits(loop_plant(plant_config))
    return np.clip(np.zeros(lower.size), np.where(np.isfinite(lower), lower, -np.inf),
                   np.where(np.isfinite(upper), upper, np.inf))


def _solve(config: TaskSpace, plant_config, prefix: str) -> TaskSolution:
    t, points = task_points(config, prefix)
    plant = loop_plant(plant_config)
    if not plant.HasFrameNamed(config.frame):
        frames = sorted({plant.get_frame(FrameIndex(i)).name() for i in range(plant.num_frames())} - {"world"})
        raise InputError(f"{prefix}.frame: the arm has no frame {config.frame!r}; its frames: {', '.join(frames)}")
    posture = task_posture(config, plant_config)
    solved = solve_path(plant, config.frame, points, posture, hold_orientation=config.orientation == "hold")
    far = np.flatnonzero(solved.residual > REACH_TOLERANCE)
    if far.size:
        k = int(far[0])
        raise InputError(f"{prefix}: inverse kinematics cannot reach point {k + 1} {points[k].round(4).tolist()} "
                         f"of {config.frame}: {solved.residual[k]:.4g} m left")
    return TaskSolution(t, points, solved.q, solved.residual, clamped_spline(t, solved.q), clamped_spline(t, points))


def task_space_solution(config: TaskSpace, plant_config, prefix: str = "reference") -> TaskSolution:
    """The IK of the path, solved once per (config, arm, file's modification time)."""
    mtime = Path(config.file).stat().st_mtime if config.file and Path(config.file).is_file() else 0.0
    key = (repr(config), mtime, repr(plant_config))  # dataclasses with lists do not hash: keyed by their text
    return SOLUTIONS.get(key, lambda: _solve(config, plant_config, prefix))


SOLUTIONS = KeyedCache("ik")  # (config, file mtime, plant config) -> its TaskSolution


def add_task_space(*, config: TaskSpace, plant_config, **kwargs):
    return add_spline(trajectory=task_space_solution(config, plant_config).joints, **kwargs)


def task_space_start(config: TaskSpace, plant_config) -> np.ndarray:
    return spline_start(task_space_solution(config, plant_config).joints)


def task_space_envelope(config: TaskSpace, plant_config):
    solution = task_space_solution(config, plant_config)
    return task_envelope(solution.joints, float(solution.t[-1]))


def task_space_period(config: TaskSpace, plant_config) -> float:
    """[s] the task's duration."""
    return float(task_space_solution(config, plant_config).t[-1])
