"""A frame's path to joint knots by Drake's ``InverseKinematics`` on the loop's plant, forward kinematics of a
frame along logged joint positions, and the arm's joint names and limits (Drake-free of systems)."""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.math import RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.plant import MultibodyPlant
from pydrake.solvers import SnoptSolver, Solve, SolverOptions

POSITION_TOLERANCE = 1e-5  # [m] a knot whose constrained solve misses its point by more is solved again by cost
OPTIMALITY_TOLERANCE = 1e-4  # SNOPT's major optimality tolerance (its default 1e-6): the posture cost's optimum
ORIENTATION_TOLERANCE = 1e-6  # [rad] with orientation held
POSTURE_WEIGHT = 1e-3  # [1/rad^2] the pull toward the home posture, for the redundant joints of a 7-joint arm
POSITION_WEIGHT = 1e4  # [1/m^2] the unreachable fallback: the least distance to the point, then the posture


def arm_joint_names(plant: MultibodyPlant) -> list[str]:
    """The one-degree-of-freedom joints' names, in velocity order (the order of q, v and tau in the loop)."""
    joints = [plant.get_joint(index) for index in plant.GetJointIndices()]
    moving = [j for j in joints if j.num_velocities() == 1]
    return [j.name() for j in sorted(moving, key=lambda j: j.velocity_start())]


def arm_limits(plant: MultibodyPlant) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(lower, upper) position limits [rad] and the velocity limit [rad/s] per joint (inf where none)."""
    return (plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits(),
            np.minimum(-plant.GetVelocityLowerLimits(), plant.GetVelocityUpperLimits()))


def frame_positions(plant: MultibodyPlant, frame_name: str, q) -> np.ndarray:
    """(len(q), 3) [m] the origin of ``frame_name`` in the world at each row of ``q`` (len(q), n)."""
    frame = plant.GetFrameByName(frame_name)
    context = plant.CreateDefaultContext()
    out = np.empty((len(q), 3))
    for i, qi in enumerate(np.asarray(q, dtype=float)):
        plant.SetPositions(context, qi)
        out[i] = plant.CalcPointsPositions(context, frame, np.zeros(3), plant.world_frame())[:, 0]
    return out


@dataclasses.dataclass
class PathSolution:
    q: np.ndarray  # (K, n) [rad] the joint knots, one per point
    residual: np.ndarray  # (K) [m] |p_frame(q_k) - point_k|


def solve_path(plant: MultibodyPlant, frame_name: str, points, home, hold_orientation: bool = False) -> PathSolution:
    """Joint knots placing ``frame_name``'s origin at each of ``points`` (K, 3) [m] in the world.

    Each knot: ``InverseKinematics`` within the joint limits, the position as a constraint, a quadratic cost
    POSTURE_WEIGHT |q - home|^2 (so the null space of a redundant arm stays near home), seeded from the last
    knot (the first from ``home``). With ``hold_orientation`` the frame keeps the orientation of the first
    knot's solution. One program serves every knot (its position bounds moved to the next point), solved to
    SNOPT's optimality tolerance OPTIMALITY_TOLERANCE: the posture cost only steers the null space, so its
    optimum need not be tight, and the program's construction is paid once. A point the constrained solve
    misses by more than POSITION_TOLERANCE (unreachable) is solved again with the distance as a cost, so its
    residual is the distance left."""
    frame = plant.GetFrameByName(frame_name)
    world = plant.world_frame()
    context = plant.CreateDefaultContext()
    home = np.asarray(home, dtype=float)
    ik = InverseKinematics(plant, with_joint_limits=True)
    q = ik.q()
    position = ik.AddPositionConstraint(frame, np.zeros(3), world, np.zeros(3), np.zeros(3))
    prog = ik.get_mutable_prog()
    prog.AddQuadraticErrorCost(POSTURE_WEIGHT * np.eye(len(home)), home, q)
    options = SolverOptions()
    options.SetOption(SnoptSolver.id(), "Major optimality tolerance", OPTIMALITY_TOLERANCE)
    seed, held = home, None
    knots, residuals = [], []
    for point in np.asarray(points, dtype=float):
        position.evaluator().UpdateLowerBound(point)
        position.evaluator().UpdateUpperBound(point)
        solution = np.asarray(Solve(prog, seed, options).GetSolution(q))
        reached = _frame_position(plant, context, frame, solution)
        if np.linalg.norm(reached - point) > POSITION_TOLERANCE:
            solution = _closest(plant, frame, world, point, home, seed, held)
            reached = _frame_position(plant, context, frame, solution)
        if hold_orientation and held is None:
            plant.SetPositions(context, solution)
            held = plant.CalcRelativeRotationMatrix(context, world, frame)
            ik.AddOrientationConstraint(world, held, frame, RotationMatrix(), ORIENTATION_TOLERANCE)
        knots.append(solution)
        residuals.append(float(np.linalg.norm(reached - point)))
        seed = solution
    return PathSolution(np.array(knots), np.array(residuals))


def _frame_position(plant, context, frame, q) -> np.ndarray:
    plant.SetPositions(context, q)
    return plant.CalcPointsPositions(context, frame, np.zeros(3), plant.world_frame())[:, 0]


def _closest(plant, frame, world, point, home, seed, held: RotationMatrix | None) -> np.ndarray:
    """The knot nearest an unreachable point: the distance as a cost (POSITION_WEIGHT), then the posture."""
    ik = InverseKinematics(plant, with_joint_limits=True)
    q = ik.q()
    ik.AddPositionCost(world, point, frame, np.zeros(3), POSITION_WEIGHT * np.eye(3))
    if held is not None:
        ik.AddOrientationConstraint(world, held, frame, RotationMatrix(), ORIENTATION_TOLERANCE)
    prog = ik.get_mutable_prog()
    prog.AddQuadraticErrorCost(POSTURE_WEIGHT * np.eye(len(home)), home, q)
    return np.asarray(Solve(prog, seed).GetSolution(q))
