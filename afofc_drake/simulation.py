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
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import EventStatus

from afofc_drake.diagrams.closed_loop import ClosedLoop, make_closed_loop_diagram
from afofc_drake.io import AtomicFolder
from afofc_drake.scenario import Scenario, dump_scenario, scenario_from_yaml_text, validate_scenario

LOG_FILE, METRICS_FILE, SCENARIO_FILE = "log.npz", "metrics.json", "scenario.yaml"
FIGURE_FILE, ERRORS_FILE = "tracking.png", "errors.png"
REPORT_FILE, REPLAY_FILE = "report.html", "replay.html"

# Arrays of log.npz, time along the first axis.
ARRAY_DOC = {
    "t": "[s] sample times",
    "q": "[rad] joint positions (plant)", "v": "[rad/s] joint velocities (plant)",
    "q_desired": "[rad]", "v_desired": "[rad/s]",
    "q_measured": "[rad] position as the controller reads it (encoder)",
    "e": "[rad, rad/s] true tracking error (q_d - q, q_d' - q')",
    "e_hat": "[rad, rad/s] observer estimate (output feedback only)",
    "v_hat": "[rad/s] q_d' - e2_hat (output feedback only)",
    "tau": "[N m] the controller's torque", "tau_applied": "[N m] the torque the plant receives (limit, + d)",
    "tau_d": "[N m] fuzzy torque", "tau_s": "[N m] robust torque",
    "theta_s": "[N m] robust adaptive gain", "theta_norm": "[N m] Frobenius norm of Theta",
    "theta_min": "[N m] smallest entry of Theta", "theta_max": "[N m] largest entry of Theta",
}


@dataclasses.dataclass
class RunResult:
    scenario: Scenario
    arrays: dict[str, np.ndarray]  # see ARRAY_DOC
    metrics: dict  # see compute_metrics and simulate ("status", "message", ...)

    @property
    def ok(self) -> bool:
        return self.metrics.get("status", "ok") == "ok"

    # Pickled through the scenario's YAML (Drake's SimulatorConfig does not pickle), so a result can
    # travel from a sweep worker to the client.
    def __getstate__(self):
        return {"scenario": dump_scenario(self.scenario), "arrays": self.arrays, "metrics": self.metrics}

    def __setstate__(self, state):
        self.scenario = scenario_from_yaml_text(state["scenario"])
        self.arrays, self.metrics = state["arrays"], state["metrics"]

    def save(self, folder, replay: bool = True) -> Path:
        """Write log.npz, metrics.json, scenario.yaml, the figures, report.html and (``replay``) the
        Meshcat replay.html into ``folder`` atomically."""
        from afofc_drake.plots import plot_errors, plot_tracking
        from afofc_drake.report import run_report

        with AtomicFolder(folder) as tmp:
            np.savez(tmp / LOG_FILE, **self.arrays)
            (tmp / METRICS_FILE).write_text(json.dumps(self.metrics, indent=2) + "\n")
            (tmp / SCENARIO_FILE).write_text(dump_scenario(self.scenario))
            figures, replay_file = [], None
            if self.arrays["t"].size > 1:  # a run that failed at once has nothing to draw
                plot_tracking(self, tmp / FIGURE_FILE)
                plot_errors(self, tmp / ERRORS_FILE)
                figures = [FIGURE_FILE, ERRORS_FILE]
                if replay:
                    from afofc_drake.replay import write_replay

                    replay_file = write_replay(self, tmp / REPLAY_FILE).name
            (tmp / REPORT_FILE).write_text(run_report(self, figures, replay_file))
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
    if err.shape[0] == 0:  # a run that stopped before the window: no figure, not a zero
        return [float("nan")] * err.shape[1]
    return np.sqrt(np.mean(err**2, axis=0)).tolist()


def _per_joint_max(values: np.ndarray) -> list[float]:
    if values.shape[0] == 0:
        return [float("nan")] * values.shape[1]
    return np.max(np.abs(values), axis=0).tolist()


def compute_metrics(arrays: dict[str, np.ndarray], steady_start: float) -> dict:
    """Tracking and torque metrics per joint [rad, N m]; steady over t >= steady_start."""
    err = arrays["q_desired"] - arrays["q"]
    steady = arrays["t"] >= steady_start
    metrics = {
        "rms_error": _per_joint_rms(err),
        "max_error": _per_joint_max(err),
        "steady_rms_error": _per_joint_rms(err[steady]),
        "steady_max_error": _per_joint_max(err[steady]),
        "peak_torque": _per_joint_max(arrays["tau"]),
        "peak_applied_torque": _per_joint_max(arrays["tau_applied"]),
        # sum_k |tau_k+1 - tau_k| / duration, at the log period: a chattering figure
        "torque_tv_per_s": (np.sum(np.abs(np.diff(arrays["tau"], axis=0)), axis=0)
                            / max(float(arrays["t"][-1] - arrays["t"][0]), 1e-12)).tolist()
        if arrays["t"].size > 1 else [float("nan")] * arrays["tau"].shape[1],
    }
    if "theta_min" in arrays and arrays["t"].size:  # the fuzzy controller's parameters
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
        "tau_applied": data.get("tau_applied", data["tau"]),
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


SLIVER_STRETCH = 1e-9  # [-] relative: far below the 0.1 % Drake stretches by, far above the 4e-16 s slivers


def apply_simulator_config(config: SimulatorConfig, simulator: Simulator) -> None:
    """Drake's ApplySimulatorConfig, plus a maximum step larger by SLIVER_STRETCH under error control.

    Drake's error-controlled step stretches by up to 0.1 % to land on an event instead of leaving a
    sliver, then clamps the stretched step back to the maximum step (IntegratorBase::
    StepOnceErrorControlledAtMost). With a log period equal to the maximum step, one step in eight then
    ends 4e-16 s short of a publish and a full RK3 step is spent on the sliver (270 of a paper run's 2088
    steps). The larger maximum lets the stretch through; that run's q moves by 5e-14 rad at most.
    """
    ApplySimulatorConfig(config, simulator)
    if config.use_error_control:
        simulator.get_mutable_integrator().set_maximum_step_size(config.max_step_size * (1 + SLIVER_STRETCH))


def make_simulator(loop: ClosedLoop, scenario: Scenario) -> Simulator:
    """A Simulator with the scenario's integrator settings and the encoder noise seed applied."""
    simulator = Simulator(loop.diagram)
    apply_simulator_config(scenario.simulator, simulator)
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


# A plant state beyond these is a diverged run (no arm of this project gets near them when it tracks).
DIVERGENCE_BOUND_Q = 1e3  # [rad] |q_j|
DIVERGENCE_BOUND_V = 1e4  # [rad/s] |q_j'|


def _state_is_finite(context) -> bool:
    """Every continuous and discrete state of the loop is finite (one sum per group is cheap)."""
    if not np.isfinite(context.get_continuous_state_vector().CopyToVector().sum()):
        return False
    discrete = context.get_discrete_state()
    return all(np.isfinite(discrete.get_vector(i).get_value().sum()) for i in range(discrete.num_groups()))


class _Watch:
    """The Simulator's monitor: stops a run that diverges or exceeds its wall-clock budget, reports progress.

    Called after every integrator step; adds no step boundaries, so a run's numbers do not change.
    """

    CHECK_EVERY = 16  # [steps]
    SUCCEEDED = EventStatus.Succeeded()

    def __init__(self, loop: ClosedLoop, duration: float, wall_budget: float | None, progress, progress_every: float):
        self.plant = loop.subsystem("plant")
        self.diagram = loop.diagram
        self.duration, self.wall_budget = duration, wall_budget
        self.progress, self.progress_every = progress, progress_every
        self.start = time.perf_counter()
        self.next_report = self.start + progress_every
        self.status, self.message = "ok", ""
        self.steps = 0

    def stop(self, status: str, message: str):
        self.status, self.message = status, message
        return EventStatus.ReachedTermination(self.diagram, message)

    def __call__(self, context):
        # Called after every step, so it must cost next to nothing: the checks run every CHECK_EVERY steps
        # (a non-finite state stays non-finite, a diverging one keeps diverging, the budget is in seconds).
        self.steps += 1
        if self.steps % self.CHECK_EVERY:
            return self.SUCCEEDED
        t = context.get_time()
        if not _state_is_finite(context):
            return self.stop("failed", f"diverged at t = {t:.4g} s: a state of the loop is not finite")
        x = self.plant.GetPositionsAndVelocities(self.plant.GetMyContextFromRoot(context))
        nq = self.plant.num_positions()
        if np.max(np.abs(x[:nq])) > DIVERGENCE_BOUND_Q or np.max(np.abs(x[nq:])) > DIVERGENCE_BOUND_V:
            return self.stop("failed", f"diverged at t = {t:.4g} s: the plant state left |q| <= "
                                       f"{DIVERGENCE_BOUND_Q:g} rad, |q'| <= {DIVERGENCE_BOUND_V:g} rad/s")
        now = time.perf_counter()
        if self.wall_budget is not None and now - self.start > self.wall_budget:
            return self.stop("timeout", f"wall-clock budget of {self.wall_budget:g} s exceeded at t = {t:.4g} s "
                                        f"of {self.duration:g} s")
        if self.progress is not None and now >= self.next_report:
            self.progress(t, self.duration, now - self.start)
            self.next_report = now + self.progress_every
        return self.SUCCEEDED


def simulate(scenario: Scenario, wall_budget: float | None = None, progress=None,
             progress_every: float = 2.0) -> RunResult:
    """Validate, build, run for ``scenario.duration`` and return logged arrays plus metrics.

    A run that fails is returned, not raised: ``metrics["status"]`` is "ok", "failed" (Drake's
    integrator gave up, a non-finite value, or a plant state beyond ``DIVERGENCE_BOUND_Q`` /
    ``DIVERGENCE_BOUND_V``, or any exception while stepping) or "timeout" (``wall_budget`` [s] of
    wall-clock exceeded), ``metrics["message"]`` says when and why, and the arrays hold the logs up
    to the time reached. ``progress(t, duration, wall)`` is called every ``progress_every`` s of wall time.
    Bad input still raises InputError, before anything is built.
    """
    validate_scenario(scenario)
    loop = make_closed_loop_diagram(scenario)
    simulator = make_simulator(loop, scenario)
    watch = _Watch(loop, scenario.duration, wall_budget, progress, progress_every)
    simulator.set_monitor(watch)
    start = time.perf_counter()
    # A diverging run overflows on its way out; the monitor's message says what happened instead.
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        try:
            simulator.Initialize()
            simulator.AdvanceTo(scenario.duration)
        except Exception as err:  # noqa: BLE001 (Drake raises RuntimeError, a Python block anything: a failed run is data)
            t = simulator.get_context().get_time()
            watch.status, watch.message = "failed", f"at t = {t:.4g} s: {' '.join(str(err).split())}"
    wall = time.perf_counter() - start
    arrays = collect_arrays(loop, simulator.get_context())
    metrics = compute_metrics(arrays, scenario.steady_start)
    metrics.update({
        "status": watch.status,
        "message": watch.message,
        "t_end": float(simulator.get_context().get_time()),
        "feedback": scenario.feedback,
        "torque_bound": loop.torque_bound,
        "joint_torque_bound": loop.joint_torque_bound,
        "wall_time_s": wall,
        "real_time_factor": simulator.get_context().get_time() / wall,
        "integrator": integrator_statistics(simulator),
    })
    return RunResult(scenario, arrays, metrics)
