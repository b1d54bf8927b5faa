"""The metrics of a task in the task space (``reference: !TaskSpace``): the frame's position from forward
kinematics of the logged q, against the task's target path, over the steady window; and the IK's residual."""

import numpy as np

from afofc_drake.diagrams.references import TaskSpace, task_space_solution
from afofc_drake.diagrams.references.common import loop_plant
from afofc_drake.models.inverse_kinematics import frame_positions
from afofc_drake.simulation.outcome import TaskSpaceMetrics

# The arrays a task-space run adds to those of ``logs.ARRAY_DOC`` (which every run has).
FRAME_ARRAYS = {
    "frame_position": "[m] the task's frame in the world, from forward kinematics of q (task-space runs only)",
    "frame_target": "[m] the task's target path at the same times (task-space runs only)",
}


def add_task_space_arrays(scenario, arrays: dict[str, np.ndarray]) -> None:
    """For a task-space run, ``FRAME_ARRAYS`` into ``arrays`` (in place); nothing for any other reference."""
    if not isinstance(scenario.reference, TaskSpace):
        return
    solution = task_space_solution(scenario.reference, scenario.plant)
    plant = loop_plant(scenario.plant)
    arrays["frame_position"] = frame_positions(plant, scenario.reference.frame, arrays["q"])
    arrays["frame_target"] = solution.target.vector_values(arrays["t"]).T if arrays["t"].size else np.zeros((0, 3))


def task_space_metrics(scenario, arrays: dict[str, np.ndarray]) -> TaskSpaceMetrics | None:
    """``frame_error_steady_rms`` and ``frame_error_steady_max`` [m] (|p - p_target| over t >= steady_start),
    ``frame_error_rms`` [m] over the whole run, and the IK's residual per knot (``ik_residual`` [m]) and its
    max (``ik_residual_max``); None for any other reference."""
    if "frame_position" not in arrays:
        return None
    solution = task_space_solution(scenario.reference, scenario.plant)
    error = np.linalg.norm(arrays["frame_position"] - arrays["frame_target"], axis=1)
    steady = error[arrays["t"] >= scenario.steady_start]
    nan = float("nan")
    return TaskSpaceMetrics(
        frame=scenario.reference.frame,
        frame_error_rms=float(np.sqrt(np.mean(error**2))) if error.size else nan,
        frame_error_steady_rms=float(np.sqrt(np.mean(steady**2))) if steady.size else nan,
        frame_error_steady_max=float(steady.max()) if steady.size else nan,
        ik_residual_max=float(solution.residual.max()),
        ik_residual=solution.residual.tolist(),
    )
