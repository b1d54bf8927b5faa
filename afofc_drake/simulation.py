"""Run a closed loop with Drake's Simulator, turn its logs into arrays and metrics, save and reload.

Knows nothing of fuzzy logic: it reads the loggers that the diagram builder returns.
"""

from __future__ import annotations

import dataclasses
import json
import time
from pathlib import Path

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator

from afofc_drake.diagrams.closed_loop import ClosedLoop, make_closed_loop_diagram
from afofc_drake.io import AtomicFolder
from afofc_drake.scenario import Scenario, dump_scenario, scenario_from_yaml_text, validate_scenario

LOG_FILE, METRICS_FILE, SCENARIO_FILE = "log.npz", "metrics.json", "scenario.yaml"
FIGURE_FILE = "tracking.png"

# Arrays of log.npz, time along the first axis.
ARRAY_DOC = {
    "t": "[s] sample times",
    "q": "[rad] joint positions (plant)", "v": "[rad/s] joint velocities (plant)",
    "q_desired": "[rad]", "v_desired": "[rad/s]",
    "q_measured": "[rad] position as the controller reads it (encoder)",
    "e": "[rad, rad/s] true tracking error (q_d - q, q_d' - q')",
    "e_hat": "[rad, rad/s] observer estimate (output feedback only)",
    "v_hat": "[rad/s] q_d' - e2_hat (output feedback only)",
    "tau": "[N m] saturated control torque", "tau_d": "[N m] fuzzy torque", "tau_s": "[N m] robust torque",
    "theta_s": "[N m] robust adaptive gain", "theta_norm": "[N m] Frobenius norm of Theta",
    "theta_min": "[N m] smallest entry of Theta", "theta_max": "[N m] largest entry of Theta",
}


@dataclasses.dataclass
class RunResult:
    scenario: Scenario
    arrays: dict[str, np.ndarray]  # see ARRAY_DOC
    metrics: dict  # see compute_metrics

    def save(self, folder) -> Path:
        """Write log.npz, metrics.json, scenario.yaml and the figure into ``folder`` atomically."""
        with AtomicFolder(folder) as tmp:
            np.savez(tmp / LOG_FILE, **self.arrays)
            (tmp / METRICS_FILE).write_text(json.dumps(self.metrics, indent=2) + "\n")
            (tmp / SCENARIO_FILE).write_text(dump_scenario(self.scenario))
            from afofc_drake.plots import plot_tracking

            plot_tracking(self, tmp / FIGURE_FILE)
        return Path(folder)


def load_result(folder) -> RunResult:
    """Reload what ``RunResult.save`` wrote."""
    folder = Path(folder)
    for name in (LOG_FILE, METRICS_FILE, SCENARIO_FILE):
        if not (folder / name).is_file():
            raise FileNotFoundError(f"{folder / name} not found: not a result folder")
    with np.load(folder / LOG_FILE) as data:
        arrays = {k: data[k] for k in data.files}
    metrics = json.loads((folder / METRICS_FILE).read_text())
    return RunResult(scenario_from_yaml_text((folder / SCENARIO_FILE).read_text()), arrays, metrics)


def _per_joint_rms(err: np.ndarray) -> list[float]:
    return np.sqrt(np.mean(err**2, axis=0)).tolist()


def compute_metrics(arrays: dict[str, np.ndarray], steady_start: float) -> dict:
    """Tracking and torque metrics per joint [rad, N m]; steady over t >= steady_start."""
    err = arrays["q_desired"] - arrays["q"]
    steady = arrays["t"] >= steady_start
    metrics = {
        "rms_error": _per_joint_rms(err),
        "max_error": np.max(np.abs(err), axis=0).tolist(),
        "steady_rms_error": _per_joint_rms(err[steady]),
        "steady_max_error": np.max(np.abs(err[steady]), axis=0).tolist(),
        "peak_torque": np.max(np.abs(arrays["tau"]), axis=0).tolist(),
    }
    if "theta_min" in arrays:  # the fuzzy controller's parameters
        metrics.update({
            "theta_min": float(arrays["theta_min"].min()),
            "theta_max": float(arrays["theta_max"].max()),
            "theta_s_final": float(arrays["theta_s"][-1]),
        })
    return metrics


def collect_arrays(loop: ClosedLoop, context) -> dict[str, np.ndarray]:
    n = loop.num_joints
    logs = {name: logger.FindLog(context) for name, logger in loop.loggers.items()}
    data = {name: log.data().T for name, log in logs.items()}
    arrays = {
        "t": logs["state"].sample_times().copy(),
        "q": data["state"][:, :n], "v": data["state"][:, n:],
        "q_desired": data["q_desired"], "v_desired": data["v_desired"],
        "q_measured": data["q_measured"], "tau": data["tau"],
    }
    arrays["e"] = np.hstack([arrays["q_desired"] - arrays["q"], arrays["v_desired"] - arrays["v"]])
    if "theta_summary" in data:  # the fuzzy controller's signals
        arrays.update({
            "tau_d": data["tau_d"], "tau_s": data["tau_s"], "theta_s": data["theta_s"][:, 0],
            "theta_norm": data["theta_summary"][:, 0], "theta_min": data["theta_summary"][:, 1],
            "theta_max": data["theta_summary"][:, 2],
        })
    if loop.feedback == "output" and "e_used" in data:
        arrays["e_hat"] = data["e_used"]
        arrays["v_hat"] = data["fuzzy_input"][:, n:]
    return {k: np.ascontiguousarray(v) for k, v in arrays.items()}


def make_simulator(loop: ClosedLoop, scenario: Scenario) -> Simulator:
    """A Simulator with the scenario's integrator settings and the encoder noise seed applied."""
    simulator = Simulator(loop.diagram)
    ApplySimulatorConfig(scenario.simulator, simulator)
    if not scenario.encoder.ideal and scenario.encoder.noise_std > 0:
        context = simulator.get_mutable_context()
        loop.diagram.SetRandomContext(context, RandomGenerator(scenario.encoder.seed))
        # SetRandomContext also re-draws the plant state; the paper starts at rest at q = 0.
        plant = loop.subsystem("plant")
        plant.SetDefaultContext(plant.GetMyMutableContextFromRoot(context))
    return simulator


def integrator_statistics(simulator: Simulator) -> dict:
    integrator = simulator.get_integrator()
    return {
        "num_steps_taken": int(integrator.get_num_steps_taken()),
        "num_derivative_evaluations": int(integrator.get_num_derivative_evaluations()),
        "num_step_shrinkages_from_error_control": int(integrator.get_num_step_shrinkages_from_error_control()),
        "largest_step_size_taken": float(integrator.get_largest_step_size_taken()),
        "smallest_adapted_step_size_taken": float(integrator.get_smallest_adapted_step_size_taken()),
    }


def simulate(scenario: Scenario) -> RunResult:
    """Validate, build, run for ``scenario.duration`` and return logged arrays plus metrics."""
    validate_scenario(scenario)
    loop = make_closed_loop_diagram(scenario)
    simulator = make_simulator(loop, scenario)
    start = time.perf_counter()
    simulator.Initialize()
    simulator.AdvanceTo(scenario.duration)
    wall = time.perf_counter() - start
    arrays = collect_arrays(loop, simulator.get_context())
    metrics = compute_metrics(arrays, scenario.steady_start)
    metrics.update({
        "feedback": scenario.feedback,
        "torque_bound": loop.torque_bound,
        "joint_torque_bound": loop.joint_torque_bound,
        "wall_time_s": wall,
        "real_time_factor": scenario.duration / wall,
        "integrator": integrator_statistics(simulator),
    })
    return RunResult(scenario, arrays, metrics)
