"""The Simulator's monitor: stops a run that diverges or exceeds its wall-clock budget, reports progress."""

from __future__ import annotations

import dataclasses
import time
import typing

import numpy as np
from pydrake.systems.framework import EventStatus

from afofc_drake.loop import ClosedLoop
from afofc_drake.simulation.metrics import steady_rms_lower_bound, steady_samples_at_most, window_worst_rms
from afofc_drake.simulation.status import RunStatus

# A plant state beyond these is a diverged run (no arm of this project gets near them when it tracks).
DIVERGENCE_BOUND_Q = 1e3  # [rad] |q_j|
DIVERGENCE_BOUND_V = 1e4  # [rad/s] |q_j'|
# A mean step below this fraction of the maximum step is a collapsed step: the loop has gone stiff (a tiny observer
# eps, huge gains) and the run would take far longer than usual. Reported by the progress line over a progress
# interval; over COLLAPSE_WINDOW consecutive steps it stops the run ("failed"). Counted in steps, not wall time, so
# that where a run stops does not depend on the machine: below the floor, 2048 steps advance less than 0.2 max_step
# of simulated time (10^4 steps per max_step; the paper preset takes 1818 steps for all of its 16 s).
COLLAPSED_STEP_FRACTION = 1e-4
COLLAPSE_WINDOW = 2048  # [steps] a multiple of RunMonitor.CHECK_EVERY


@dataclasses.dataclass
class ProgressReport:
    """What ``simulate`` passes to its ``progress`` callback every ``progress_every`` s of wall time."""

    t: float  # [s] simulated time reached
    duration: float  # [s] the scenario's duration
    wall: float  # [s] wall time so far
    mean_step: float  # [s] the integrator's mean step since the last report
    collapsed: bool  # mean_step < COLLAPSED_STEP_FRACTION x the maximum step
    likely_cause: str  # the scenario's parameters that most often make a step collapse

    def line(self) -> str:
        text = (f"t = {self.t:.2f} / {self.duration:g} s simulated, {self.wall:.0f} s wall, "
                f"step {self.mean_step:.2g} s")
        if self.collapsed:
            text += f" (the step has collapsed; likely cause: {self.likely_cause})"
        return text


def _state_is_finite(context) -> bool:
    """Every continuous and discrete state of the loop is finite (one sum per group is cheap)."""
    if not np.isfinite(context.get_continuous_state_vector().CopyToVector().sum()):
        return False
    discrete = context.get_discrete_state()
    return all(np.isfinite(discrete.get_vector(i).get_value().sum()) for i in range(discrete.num_groups()))


@dataclasses.dataclass
class PeriodCheck:
    """A study's look at a run at the end of each reference period (t = p ``period``, p = 1, 2, ... before the
    run's end): ``decide(p, value)`` gets the worst joint's RMS tracking error [rad] over the last ``window``
    share of that period and returns True to stop the run there (status "pruned")."""

    period: float  # [s] the reference's period
    decide: typing.Callable[[int, float], bool]
    window: float = 1.0  # [-] in (0, 1]: the share of the period, up to its end, that the value covers


@dataclasses.dataclass
class SteadyBound:
    """A study's exact stop: end a run ("pruned") once its worst joint's steady RMS error is sure to end above
    ``stop_above`` (``metrics.steady_rms_lower_bound``), looked at every ``every`` of simulated time in the steady
    window. Unlike a ``PeriodCheck``'s pruner it predicts nothing: the run it stops could not have ended at or
    below ``stop_above``."""

    stop_above: float  # [rad]
    every: float = 0.25  # [s] simulated time between looks


class RunMonitor:
    """Called by the Simulator after every integrator step (``__call__``), or, for a loop with nothing continuous,
    between the pieces a run advances by (``look``, see ``chunk``); adds no step boundaries, so a run's numbers do
    not change. Stops a run whose state is not finite or leaves the divergence bounds ("failed"), or that exceeds
    ``wall_budget`` [s] ("timeout"); calls ``progress(ProgressReport)`` every ``progress_every`` s of wall time,
    and ``period_check`` (a ``PeriodCheck``) once a reference period has been logged; with ``steady_bound`` (a
    ``SteadyBound``) it stops a run that can no longer end at or below its ``stop_above``.
    """

    CHECK_EVERY = 16  # [steps]
    LOOK_EVERY = 0.05  # [s] simulated, about: the piece a loop with nothing continuous advances by between looks
    SUCCEEDED = EventStatus.Succeeded()

    def __init__(self, loop: ClosedLoop, duration: float, max_step: float, wall_budget: float | None, progress,
                 progress_every: float, likely_cause: str = "", period_check: PeriodCheck | None = None,
                 steady_bound: SteadyBound | None = None):
        self.loop = loop
        self.plant = loop.subsystem("plant")
        self.diagram = loop.diagram
        self.duration, self.max_step, self.wall_budget = duration, max_step, wall_budget
        self.progress, self.progress_every, self.likely_cause = progress, progress_every, likely_cause
        self.start = time.perf_counter()
        self.next_report = self.start + progress_every
        self.status, self.message = RunStatus.OK, ""
        self.steps = 0
        self.last_report_t, self.last_report_steps = 0.0, 0
        self.window_t, self.window_steps = 0.0, 0  # where the current COLLAPSE_WINDOW of steps began
        self.period_check, self.periods_checked = period_check, 0
        self.steady_bound, self.lower_bound = steady_bound, None  # the bound that stopped the run [rad]
        if steady_bound is not None:
            scenario = loop.scenario
            self.steady_start, self.next_bound_look = scenario.steady_start, scenario.steady_start + steady_bound.every
            self.most_samples = steady_samples_at_most(scenario.steady_start, duration, scenario.log_period)

    def stop(self, status: RunStatus, message: str):
        self.status, self.message = status, message
        return EventStatus.ReachedTermination(self.diagram, message)

    def chunk(self, tick: float) -> float | None:
        """[s] What ``simulate`` advances by between ``look``s for a loop with nothing continuous, whose every state
        changes only at its ticks (``tick`` [s]), so that stopping between ticks changes no number: a whole number
        of ticks near LOOK_EVERY. None for a loop with continuous state, which the Simulator calls after every step
        instead (a stop there would add a step boundary)."""
        if self.diagram.num_continuous_states() > 0 or tick <= 0:
            return None
        return max(1, round(self.LOOK_EVERY / tick)) * tick

    def __call__(self, context):
        # Called after every step, so it must cost next to nothing: the checks run every CHECK_EVERY steps
        # (a non-finite state stays non-finite, a diverging one keeps diverging, the budget is in seconds).
        self.steps += 1
        if self.steps % self.CHECK_EVERY:
            return self.SUCCEEDED
        return self.look(context)

    def look(self, context):
        """The checks, at the context's time: EventStatus.Succeeded(), or a termination with ``status`` set."""
        t = context.get_time()
        if not _state_is_finite(context):
            return self.stop(RunStatus.FAILED, f"diverged at t = {t:.4g} s: a state of the loop is not finite")
        x = self.plant.GetPositionsAndVelocities(self.plant.GetMyContextFromRoot(context))
        nq = self.plant.num_positions()
        if np.max(np.abs(x[:nq])) > DIVERGENCE_BOUND_Q or np.max(np.abs(x[nq:])) > DIVERGENCE_BOUND_V:
            return self.stop(RunStatus.FAILED, f"diverged at t = {t:.4g} s: the plant state left |q| <= "
                                               f"{DIVERGENCE_BOUND_Q:g} rad, |q'| <= {DIVERGENCE_BOUND_V:g} rad/s")
        if self.steps - self.window_steps >= COLLAPSE_WINDOW:
            mean_step = (t - self.window_t) / (self.steps - self.window_steps)
            if mean_step < COLLAPSED_STEP_FRACTION * self.max_step:
                return self.stop(RunStatus.FAILED, f"the step collapsed at t = {t:.4g} s: its mean over the last "
                                                   f"{self.steps - self.window_steps} steps was {mean_step:.2g} s, "
                                                   f"below {COLLAPSED_STEP_FRACTION:g} x the maximum step of "
                                                   f"{self.max_step:g} s")
            self.window_t, self.window_steps = t, self.steps
        now = time.perf_counter()
        if self.wall_budget is not None and now - self.start > self.wall_budget:
            return self.stop(RunStatus.TIMEOUT, f"wall-clock budget of {self.wall_budget:g} s exceeded at "
                                                f"t = {t:.4g} s of {self.duration:g} s")
        if self.progress is not None and now >= self.next_report:
            mean_step = (t - self.last_report_t) / max(self.steps - self.last_report_steps, 1)
            self.progress(ProgressReport(t, self.duration, now - self.start, mean_step,
                                         mean_step < COLLAPSED_STEP_FRACTION * self.max_step, self.likely_cause))
            self.next_report = now + self.progress_every
            self.last_report_t, self.last_report_steps = t, self.steps
        check = self.period_check
        if check is not None and t >= (self.periods_checked + 1) * check.period and t < self.duration:
            self.periods_checked += 1
            p = self.periods_checked
            end = p * check.period
            start = end - check.window * check.period
            value = window_worst_rms(*logged_error(self.loop, context), start, end)
            if check.decide(p, value):
                return self.stop(RunStatus.PRUNED, f"pruned at the end of reference period {p} (t = {end:g} s): the worst "
                                           f"joint's RMS error over t in [{start:g}, {end:g}] s was {value:.3g} rad")
        bound = self.steady_bound
        if bound is not None and self.next_bound_look <= t < self.duration:
            self.next_bound_look = t + bound.every
            value = steady_rms_lower_bound(*logged_error(self.loop, context), self.steady_start, self.most_samples)
            if value > bound.stop_above:
                self.lower_bound = value
                return self.stop(RunStatus.PRUNED, f"pruned at t = {t:.4g} s: its worst joint's steady RMS error will be at "
                                           f"least {value:.3g} rad, above {bound.stop_above:.3g} rad, whatever the "
                                           "rest of the run gives")
        return self.SUCCEEDED


def logged_error(loop: ClosedLoop, context) -> tuple[np.ndarray, np.ndarray]:
    """(t, q_d - q) as logged so far."""
    t, data = loop.signal_logs(context)
    return t, data["q_desired"] - data["state"][:, : loop.num_joints]
