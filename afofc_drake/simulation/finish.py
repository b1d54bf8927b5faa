"""The one end of every run, in one process (``simulate``) or over LCM (the arm's and the controller's processes):
its figures measured from its arrays, with what the runner knows of it, as one ``Outcome`` (typed ``Metrics``),
which ``pages.save_run_with_pages`` writes the same for all three."""

from __future__ import annotations

import dataclasses

import numpy as np

from afofc_drake.scenario import Scenario
from afofc_drake.simulation.metrics import compute_metrics, limit_flags, lost_bounds, lost_joints, smoothness_metrics
from afofc_drake.simulation.outcome import Metrics, Outcome
from afofc_drake.simulation.status import RunStatus
from afofc_drake.simulation.task_metrics import task_space_metrics


@dataclasses.dataclass
class PlantLimits:
    """What the torque the plant received is held to, for the runs that drive a plant (the controller's has none):
    the bound whose share of the steady window is ``time_at_bound``, the position limits the reference is checked
    against, and the model's effort limits (the smoothness' rate limits)."""

    torque_bound: np.ndarray | list[float]  # [N m] per joint
    lower: np.ndarray  # [rad]
    upper: np.ndarray  # [rad]
    effort: np.ndarray | list[float]  # [N m] per joint (inf: none)


def torque_samples(arrays: dict[str, np.ndarray], scenario: Scenario) -> tuple[np.ndarray, np.ndarray, float]:
    """(t [s], the torque the plant receives [N m], their period [s]) as the smoothness metrics read them: at every
    tick of a sampled loop, at the log period of a continuous one."""
    if "tau_tick" in arrays:
        return arrays["t_tick"], arrays["tau_tick"], scenario.sampling.period
    return arrays["t"], arrays["tau_applied"], scenario.log_period


def lost_status(scenario: Scenario, arrays: dict[str, np.ndarray], status: RunStatus, message: str,
                position_limits=None) -> tuple[RunStatus, str]:
    """``status`` as it is, or ``LOST`` with its message for a run that ran to its end (``OK``) with its tracking
    error past ``lost_error`` on a joint, or past ``lost_range_share`` of a joint's range ((lower, upper) [rad],
    ``position_limits``; none: lost_error alone) where that is less."""
    if status != RunStatus.OK or "q" not in arrays:
        return status, message
    lower, upper = position_limits if position_limits is not None else (None, None)
    lost = lost_joints(arrays, lost_bounds(scenario.lost_error, lower, upper, scenario.lost_range_share))
    if not lost:
        return status, message
    j, worst, at, bound = lost[0]
    passed = f"lost_error = {bound:g} rad" if bound == scenario.lost_error else \
        f"{bound:.3g} rad (lost_range_share = {scenario.lost_range_share:g} of its range)"
    return RunStatus.LOST, (f"the arm is lost: joint {j + 1}'s tracking error passed {passed} at t = {at:.4g} s "
                            f"(largest {worst:.3g} rad)")


def finish_run(scenario: Scenario, arrays: dict[str, np.ndarray], status: RunStatus, message: str,
               wall_time_s: float, facts: Metrics, limits: PlantLimits | None = None,
               position_limits=None) -> Outcome:
    """A run's ``Outcome``: the figures of its ``arrays`` (none where it logged no sample: tracking, torque peaks,
    the fuzzy law's theta, a task-space reference's; with ``limits``, the limit flags and the torque's smoothness,
    whose warnings follow the flags'), then every field that the runner set in ``facts`` (its time reached, its
    bounds, its integrator, its driver's counts, an LCM process' fault and timing). A run that ran to its end with
    the arm lost ends ``LOST`` (``lost_status``, the joints' ranges from ``limits`` or ``position_limits``)."""
    if position_limits is None and limits is not None:
        position_limits = (limits.lower, limits.upper)
    status, message = lost_status(scenario, arrays, status, message, position_limits)
    measured = Metrics()
    if arrays["t"].size:
        measured = dataclasses.replace(compute_metrics(arrays, scenario.steady_start),
                                       task_space=task_space_metrics(scenario, arrays))
        if limits is not None:
            flags = limit_flags(arrays, scenario.steady_start, limits.torque_bound, limits.lower, limits.upper)
            config = scenario.smoothness
            smooth, rough = smoothness_metrics(*torque_samples(arrays, scenario), scenario.steady_start, config.cutoff,
                                               config.warn_share, config.rate_limits(limits.effort), config.rate_share)
            measured = dataclasses.replace(measured, time_at_bound=flags.time_at_bound,
                                           warnings=flags.warnings + rough, smoothness=smooth)
    told = {f.name: getattr(facts, f.name) for f in dataclasses.fields(facts)
            if f.name not in ("warnings", "extra") and getattr(facts, f.name) is not None}
    return Outcome(scenario, status, message, dataclasses.replace(measured, **told), arrays, wall_time_s)
