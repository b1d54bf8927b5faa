"""Run a closed loop with Drake's Simulator: a scenario in, an ``Outcome`` (status, metrics, arrays) out.

Knows nothing of fuzzy logic (it reads the loggers the diagram builder returns), nor of files or
pages: ``afofc_drake.results`` saves a result, ``afofc_drake.pages`` draws it.
"""

from __future__ import annotations

import time

import numpy as np
from pydrake.multibody.tree import RotationalInertia, SpatialInertia
from pydrake.systems.analysis import Simulator

from afofc_drake.loop import ClosedLoop, make_closed_loop_diagram
from afofc_drake.models import plant_effort_limits
from afofc_drake.models.robots import payload_body
from afofc_drake.scenario import Scenario, likely_causes
from afofc_drake.simulation.finish import PlantLimits, finish_run
from afofc_drake.simulation.logs import collect_arrays
from afofc_drake.simulation.monitor import PeriodCheck, RunMonitor, SteadyBound
from afofc_drake.simulation.outcome import Metrics, Outcome
from afofc_drake.simulation.simulator import integrator_statistics, make_simulator
from afofc_drake.simulation.status import RunStatus
from afofc_drake.simulation.task_metrics import add_task_space_arrays


def add_payload(loop, context, payload) -> None:
    """The payload's link's spatial inertia (``payload.body``, the last link by default) plus a point mass of
    ``payload.mass`` [kg] at ``payload.offset`` [m] in its frame, set in the plant's context (a parameter change: the
    run goes on from the same state)."""
    plant = loop.subsystem("plant")
    plant_context = plant.GetMyMutableContextFromRoot(context)
    body = payload_body(plant, payload.body)
    inertia = body.CalcSpatialInertiaInBodyFrame(plant_context)
    inertia += SpatialInertia.MakeFromCentralInertia(payload.mass, np.asarray(payload.offset, dtype=float),
                                                      RotationalInertia(0.0, 0.0, 0.0))  # a point mass
    body.SetSpatialInertiaInBodyFrame(plant_context, inertia)


def simulate(scenario_or_loop: Scenario | ClosedLoop, wall_budget: float | None = None, progress=None,
             progress_every: float = 2.0, period_check: PeriodCheck | None = None,
             steady_bound: SteadyBound | None = None) -> Outcome:
    """Run a loop for its scenario's ``duration`` and return logged arrays plus metrics.

    ``scenario_or_loop`` is a scenario (its loop is built here, ``loop.make_closed_loop_diagram``, which checks
    a plain ``Scenario`` and builds a ``CheckedScenario`` as it is) or a ``ClosedLoop`` built and perhaps changed
    by the caller: its diagram runs as it is, with the settings (duration, integrator, seed, payload) of the scenario it was built from.

    A run that fails is returned, not raised: the outcome's ``status`` is "ok", "failed" (Drake's
    integrator gave up, a non-finite value, or a plant state beyond ``DIVERGENCE_BOUND_Q`` /
    ``DIVERGENCE_BOUND_V``, or any exception while stepping) or "timeout" (``wall_budget`` [s] of
    wall-clock exceeded), its ``message`` says when and why, and the arrays hold the logs up
    to the time reached. ``progress(report)`` is called with a ``ProgressReport`` (time reached, wall
    time, mean step, and whether the step has collapsed) every ``progress_every`` s of wall time.
    ``period_check`` (``monitor.PeriodCheck``) looks at the run after each reference period and may stop it
    ("pruned": a tuner's hopeless trial), and ``steady_bound`` (``monitor.SteadyBound``) stops it ("pruned") once its
    steady RMS error is sure to end above a threshold, with that bound in ``metrics.steady_rms_lower_bound``;
    like the rest of the monitor they add no step boundary.
    The metrics include the torque's smoothness (``metrics.smoothness_metrics`` on ``finish.torque_samples``: every tick
    of a sampled loop), and ``metrics.warnings`` names each joint that chatters.
    Bad input still raises InputError, before anything is built.
    """
    if isinstance(scenario_or_loop, ClosedLoop):
        loop = scenario_or_loop
        if loop.scenario is None:
            raise ValueError("simulate: this ClosedLoop has no scenario (build it with loop.make_closed_loop_diagram)")
    else:
        loop = make_closed_loop_diagram(scenario_or_loop)
    scenario = loop.scenario
    simulator = make_simulator(loop, scenario)
    watch = RunMonitor(loop, scenario.duration, scenario.simulator.max_step_size, wall_budget, progress,
                       progress_every, likely_causes(scenario), period_check, steady_bound)
    chunk = watch.chunk(scenario.sampling.period)
    if chunk is None:
        simulator.set_monitor(watch)
    start = time.perf_counter()
    # A diverging run overflows on its way out; the monitor's message says what happened instead.
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        try:
            simulator.Initialize()
            if scenario.payload.mass > 0:  # the plant changes while the arm moves; no controller is told
                _advance(simulator, watch, scenario.payload.at_time, chunk, scenario.sampling.period)
                if watch.status == RunStatus.OK:
                    add_payload(loop, simulator.get_mutable_context(), scenario.payload)
            if watch.status == RunStatus.OK:
                _advance(simulator, watch, scenario.duration, chunk, scenario.sampling.period)
        except Exception as err:  # noqa: BLE001 (Drake raises RuntimeError, a Python block anything: a failed run is data)
            t = simulator.get_context().get_time()
            watch.status, watch.message = RunStatus.FAILED, f"at t = {t:.4g} s: {' '.join(str(err).split())}"
    wall = time.perf_counter() - start
    arrays = collect_arrays(loop, simulator.get_context())
    add_task_space_arrays(scenario, arrays)
    t_end = float(simulator.get_context().get_time())
    status, message = watch.status, watch.message
    plant = loop.subsystem("plant")
    effort = plant_effort_limits(scenario.plant).tolist()  # [N m] the model file's (inf: none)
    facts = Metrics(t_end=t_end, feedback=scenario.feedback, torque_bound=loop.torque_bound,
                    joint_torque_bound=loop.joint_torque_bound, effort_limits=effort,
                    real_time_factor=simulator.get_context().get_time() / wall,
                    integrator=integrator_statistics(simulator), steady_rms_lower_bound=watch.lower_bound,
                    driver=None if loop.driver is None else loop.driver.counts(simulator.get_context()))
    limits = PlantLimits(loop.joint_torque_bound, plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits(),
                         effort)
    return finish_run(scenario, arrays, status, message, wall, facts, limits)


def _advance(simulator: Simulator, watch: RunMonitor, to: float, chunk: float | None, tick: float) -> None:
    """Advance to ``to`` [s]: at once, the Simulator calling ``watch`` after every step (``chunk`` None), or ``chunk``
    [s] at a time with a ``watch.look`` after each, until ``to`` or a stop: a loop with nothing continuous changes
    only at its ticks, so its numbers are the same, and Python is not entered at every tick to be told so."""
    if chunk is None:
        simulator.AdvanceTo(to)
        return
    context = simulator.get_context()
    while watch.status == RunStatus.OK and context.get_time() < to:
        t = context.get_time()
        simulator.AdvanceTo(min(t + chunk, to))
        watch.steps += round((context.get_time() - t) / tick)  # the ticks: a discrete loop's steps
        watch.look(context)
