"""``afofc control``: the controller as its own process. At every status it steps the controller's diagram to the
status' tick (the updates of ticks whose status never came), fixes the measured q (and q') on it, and publishes the
command: the status' utime echoed, the measured q in joint_position (the real iiwa driver reads it in torque mode),
the torque. Then, with the command out, it takes the tick's own update (the observer's step, Theta's and
theta_s'), and moves the clock to the next tick, which the next status would otherwise wait for: a status costs
its torque alone. A second status of a tick already answered gets the same command again.

Its tick 0 is the first status it answers (a real driver stamps its status with the host's clock; the simulated
arm with its own time from 0). It warms its compiled kernels (one evaluation at the home posture) before it waits
for the first status, and stops at the scenario's end, when the status stops for ``status_timeout``, or on Ctrl-C
(``KeyboardInterrupt``: the caller prints one line and still saves the folder).
"""

from __future__ import annotations

import sys
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Diagram, LeafSystem

from afofc_drake.diagrams.references.common import loop_plant
from afofc_drake.hardware.lcm_common import Inbox, tick_of
from afofc_drake.hardware.lcm_wire import BadMessage, CommandWriter, StatusReader
from afofc_drake.hardware.realtime import realtime_loop, request_realtime
from afofc_drake.loop.controller import ControllerLoop, make_controller_diagram
from afofc_drake.scenario import Scenario
from afofc_drake.simulation.finish import finish_run
from afofc_drake.simulation.outcome import Metrics, Outcome
from afofc_drake.simulation.status import RunStatus
from afofc_drake.simulation.timing import ControllerTiming, TimingHistogram
from afofc_drake.validation import InputError


class NoStatus(RuntimeError):
    """No first status came (no arm, or another LCM URL): not bad input; the one line says what to check."""


class ControllerProcess:
    def __init__(self, scenario: Scenario, lcm, log=None, hold_off: float = 0.0):
        self.scenario, self.lcm = scenario, lcm
        self.hold_off = hold_off  # [s] statuses are not answered for this long after the first (a driver's guard)
        self.first_status_wall: float | None = None
        self.utime0: int | None = None  # the first answered status' utime: tick 0 (a real driver stamps host time)
        self.log = log or (lambda line: print(line, file=sys.stderr, flush=True))
        self.loop: ControllerLoop = make_controller_diagram(scenario)
        self.h = scenario.sampling.period
        self.last_tick = round(scenario.duration / self.h)
        self.log_every = max(1, round(scenario.log_period / self.h))
        self.driver = scenario.driver
        self.warm()
        self.simulator = Simulator(self.loop.diagram)
        self.context = self.simulator.get_mutable_context()
        self.loop.set_initial_values(self.context)
        n = self.loop.num_joints
        # Fixed once: each status writes into these values in place (a new FixValue would allocate, and free the
        # old one under whoever holds it); GetMutableData tells the diagram that they changed.
        self.q_fixed = self.loop.q_input.FixValue(self.context, scenario.home)
        self.v_fixed = None if self.loop.v_input is None else self.loop.v_input.FixValue(self.context, np.zeros(n))
        self.simulator.Initialize()
        self.logger_context = self.loop.logger.GetMyContextFromRoot(self.context)
        # Room for every log entry of the run: a full log grows by copying itself, within the tick that fills it.
        self.loop.logger.GetMutableLog(self.logger_context).Reserve(self.last_tick // self.log_every + 2)
        self.reader = StatusReader(self.driver, n)  # the status' q, q' read into preallocated vectors
        self.writer = CommandWriter(self.driver, n)  # the command written into a preallocated message
        # The newest status at each handling (a controller a tick behind answers the newest, not the one before).
        self.inbox = Inbox(lcm, self.driver.status_channel, self._on_status, latest_only=True)
        self.tick: int | None = None  # the tick of the last status answered (its update done)
        self.answered = np.zeros(n)  # [N m] the torque sent for that tick
        self.last_status_wall: float | None = None
        # Per tick answered, preallocated (row = tick): [s] status received -> command published, its CPU time
        # (without the waits a loaded machine adds), and the wall times [s] of the two (for the lateness).
        size = self.last_tick + 1
        self.compute, self.compute_cpu = np.full(size, np.nan), np.full(size, np.nan)
        self.update = np.full(size, np.nan)  # [s] command published -> the tick's update done
        self.received, self.published = np.full(size, np.nan), np.full(size, np.nan)
        self.realtime = None  # realtime.RealtimeSetup: what the loop asked of the system and got
        self.skipped = 0  # ticks whose status never came (the gaps between answered statuses' ticks)
        self.ignored = {"undecodable": 0, "wrong_num_joints": 0, "stale": 0}
        self.error: Exception | None = None

    def warm(self) -> None:
        """Evaluate the torque once at the home posture on a throwaway context: compiled kernels load (or compile)
        now, not at the first tick."""
        context = self.loop.diagram.CreateDefaultContext()
        self.loop.set_initial_values(context)
        self.loop.q_input.FixValue(context, self.scenario.home)
        if self.loop.v_input is not None:
            self.loop.v_input.FixValue(context, np.zeros(self.loop.num_joints))
        self.loop.tau.Eval(context)

    def _on_status(self, data: bytes) -> None:
        start, start_cpu = time.perf_counter(), time.thread_time()
        try:
            utime = self.reader.read(data)  # into self.reader.q, .v
        except BadMessage as bad:
            self.ignored[bad.reason] += 1
            return
        if self.first_status_wall is None:
            self.first_status_wall = start
        if start - self.first_status_wall < self.hold_off:
            return
        if self.utime0 is None:
            self.utime0 = utime
        tick = tick_of(utime - self.utime0, self.h)
        if self.tick is not None and tick < self.tick:
            self.ignored["stale"] += 1
            return
        new = self.tick is None or tick > self.tick
        try:
            if not new:  # the tick's update is done: its command again (the same q gives the same torque)
                self.writer.write(utime, self.reader.q, self.answered)
                self.inbox.publish(self.driver.command_channel, self.writer.buffer)
                self.last_status_wall = time.perf_counter()
                return
            if tick > 0:
                if self.tick is not None:
                    self.skipped += tick - self.tick - 1
                # To this tick: the updates of the ticks in between (a status that never came), with the q last read.
                # The clock is already here when the last status was the tick before (moved on after its update).
                if self.context.get_time() < tick * self.h:
                    self.simulator.AdvanceTo(tick * self.h)
            self.q_fixed.GetMutableData().get_mutable_value().SetFromVector(self.reader.q)
            if self.v_fixed is not None:
                self.v_fixed.GetMutableData().get_mutable_value().SetFromVector(self.reader.v)
            self.answered[:] = self.loop.tau.Eval(self.context)
            self.writer.write(utime, self.reader.q, self.answered)
            self.inbox.publish(self.driver.command_channel, self.writer.buffer)
        except Exception as err:  # noqa: BLE001 (an LCM handler cannot raise through C++: kept, raised after)
            self.error = err
            return
        self.last_status_wall = time.perf_counter()
        if tick <= self.last_tick:
            self.compute[tick] = self.last_status_wall - start
            self.compute_cpu[tick] = time.thread_time() - start_cpu
            self.received[tick], self.published[tick] = start, self.last_status_wall
        self.tick = tick
        try:
            if tick % self.log_every == 0:
                self.loop.logger.ForcedPublish(self.logger_context)
            # This tick's update now, after the command went out, not when the next status comes: AdvanceTo at the
            # context's own time performs the updates due then (with the q just fixed) and goes no further. Then the
            # clock to the next tick, which leaves that tick's updates due (they read the next status' q): the next
            # status then costs its torque alone; the arithmetic and its order are the same.
            self.simulator.AdvanceTo(tick * self.h)
            if tick < self.last_tick:
                self.simulator.AdvanceTo((tick + 1) * self.h)
        except Exception as err:  # noqa: BLE001
            self.error = err
            return
        if tick <= self.last_tick:
            self.update[tick] = time.perf_counter() - self.last_status_wall

    def lateness(self) -> np.ndarray:
        """[s] per tick answered from tick 1 on: how long after its tick's time the command went out. Tick k's time
        is k h after an origin such that the earliest status from tick k on came at its tick's time (the two
        processes' clocks are the one host's, but the arm's start is not known here, and the arm's clock slips
        forward, never back, when its own process is held: ``ArmTiming.clock_slip``). Tick 0 is left out: its
        status is the arm's start guard's, answered before the arm's clock starts."""
        answered = ~np.isnan(self.received)
        answered[0] = False
        ticks = np.flatnonzero(answered)
        if not ticks.size:
            return np.zeros(0)
        offsets = self.received[answered] - ticks * self.h
        origin = np.minimum.accumulate(offsets[::-1])[::-1]  # the earliest offset from each tick on
        return self.published[answered] - (origin + ticks * self.h)

    def timing(self) -> ControllerTiming:
        compute = self.compute[~np.isnan(self.compute)]
        answered = int(compute.size)
        return ControllerTiming(
            compute=TimingHistogram.of(compute),
            compute_cpu=TimingHistogram.of(self.compute_cpu[~np.isnan(self.compute_cpu)]),
            update=TimingHistogram.of(self.update[~np.isnan(self.update)]),
            lateness=TimingHistogram.of(self.lateness()),
            statuses_answered=answered, statuses_missed=self.skipped,
            missed_share=self.skipped / (answered + self.skipped) if answered else 0.0,
            ignored_statuses=dict(self.ignored), realtime=self.realtime)

    def result(self, status: RunStatus, message: str, wall: float) -> Outcome:
        n = self.loop.num_joints
        log = self.loop.logger.FindLog(self.context)
        data = {name: log.data()[rows].T for name, rows in self.loop.logged_rows.items()}
        arrays = {"t": log.sample_times().copy(), "q": data["q_measured"], "q_desired": data["q_desired"],
                  "v_desired": data["v_desired"], "q_measured": data["q_measured"], "tau": data["tau"],
                  "tau_applied": data["tau"]}
        # What the controller saw: the measured q, and its velocity estimate (q_d' - e2_hat), or the status' q'.
        if "e_used" in data:
            arrays["v"] = data["v_desired"] - data["e_used"][:, n:]
        else:
            arrays["v"] = np.gradient(data["q_measured"], arrays["t"], axis=0) if arrays["t"].size > 1 \
                else np.zeros_like(data["q_measured"])
        arrays["e"] = np.hstack([arrays["q_desired"] - arrays["q"], arrays["v_desired"] - arrays["v"]])
        if "theta_summary" in data:
            arrays.update({"tau_d": data["tau_d"], "tau_s": data["tau_s"], "theta_s": data["theta_s"][:, 0],
                           "theta_norm": data["theta_summary"][:, 0], "theta_min": data["theta_summary"][:, 1],
                           "theta_max": data["theta_summary"][:, 2]})
        if self.scenario.feedback == "output" and "e_used" in data:
            arrays["e_hat"] = data["e_used"]
            arrays["v_hat"] = arrays["v"]
        arrays = {k: np.ascontiguousarray(v) for k, v in arrays.items()}
        t_end = (self.tick or 0) * self.h
        facts = Metrics(t_end=t_end, feedback=self.scenario.feedback, process="control",
                        torque_bound=self.loop.torque_bound, joint_torque_bound=self.loop.joint_torque_bound,
                        real_time_factor=t_end / wall if wall else float("nan"),
                        integrator={"num_steps_taken": self.tick or 0}, timing=self.timing())
        # No plant here: the limit flags and the torque's smoothness are the arm's; the arm's joint ranges (from its
        # model) judge a lost arm as the arm's process does.
        arm = loop_plant(self.scenario.plant)
        return finish_run(self.scenario, arrays, status, message, wall, facts,
                          position_limits=(arm.GetPositionLowerLimits(), arm.GetPositionUpperLimits()))

    def handle(self, timeout_s: float) -> None:
        self.inbox.handle(timeout_s)
        if self.error is not None:
            raise self.error

    @property
    def done(self) -> bool:
        return self.tick is not None and self.tick >= self.last_tick


def require_compiled(loop: ControllerLoop) -> None:
    """InputError unless the controller's tick runs no Python block but the compiled law (``ControllerLaw``, or
    ``ObservedControllerLaw``, the sampled output-feedback form's: one compiled call each) and the
    logger's ``ParameterMonitor`` (evaluated at the log ticks only)."""
    allowed = ("ControllerLaw", "ObservedControllerLaw", "ParameterMonitor")

    def python_leaves(system):
        for sub in system.GetSystems():
            if isinstance(sub, Diagram):
                yield from python_leaves(sub)
            elif isinstance(sub, LeafSystem) and not type(sub).__module__.startswith("pydrake") \
                    and type(sub).__name__ not in allowed:
                yield f"{sub.get_name()} ({type(sub).__name__})"

    found = list(python_leaves(loop.diagram))
    if found:
        raise InputError(f"control --realtime runs the compiled law only: this controller ticks Python blocks "
                         f"({', '.join(found)}); use the fuzzy controller, or run without --realtime")


def run_control(scenario: Scenario, lcm, url: str = "", first_status_timeout: float = 10.0,
                status_timeout: float = 0.5, hold_off: float = 0.0, log=None, realtime: bool = False,
                priority: int = 80, cpu: int | None = None) -> Outcome:
    """Answer statuses until the scenario's end. No first status within ``first_status_timeout`` [s]: ``NoStatus``
    (what to check); the status stopping for ``status_timeout`` [s]: a result with status "stopped". Ctrl-C: a
    result with status "interrupted". ``hold_off`` [s]: answer no status for this long after the first (the iiwa
    driver aborts on a command within 0.25 s of its first status). ``realtime``: the compiled law only
    (``require_compiled``), SCHED_FIFO at ``priority``, locked memory and ``cpu`` (``realtime.request_realtime``;
    what was granted is logged and in the result's timing), and the garbage collector off for the loop."""
    control = ControllerProcess(scenario, lcm, log, hold_off)
    if realtime:
        require_compiled(control.loop)
        control.realtime = request_realtime(priority, cpu)
    with realtime_loop(control.realtime, control.log, "control"):
        status, message, wall = _answer(control, scenario, url, first_status_timeout, status_timeout)
    return control.result(status, message, wall)


def _answer(control: ControllerProcess, scenario: Scenario, url: str, first_status_timeout: float,
            status_timeout: float) -> tuple[RunStatus, str, float]:
    """Answer until the end (``NoStatus`` if no first status came): (the run's status, its message, its wall time
    [s] from the first status answered)."""
    channel = scenario.driver.status_channel
    control.log(f"control: warmed; waiting for {channel} on {url or 'the bus'} ...")
    start = time.perf_counter()
    while control.tick is None:
        control.handle(0.05)
        if control.first_status_wall is None and time.perf_counter() - start > first_status_timeout:
            raise NoStatus(f"no status on {channel} at {url} within {first_status_timeout:g} s: is `afofc arm` "
                           "running on the same --lcm URL and the same driver? For udpm, the multicast route: `ip "
                           "route get 239.255.76.67` must name an interface (on one host: `sudo ip route add "
                           "224.0.0.0/4 dev lo`, and `ip link set lo multicast on`); without it DrakeLcm falls back "
                           "to memq silently and the two processes never hear each other")
    begin = time.perf_counter()
    status, message = RunStatus.OK, ""
    try:
        while not control.done:
            control.handle(0.01)
            if time.perf_counter() - control.last_status_wall > status_timeout:
                status = RunStatus.STOPPED
                message = (f"the status stopped at t = {control.tick * control.h:.4g} s (none for "
                           f"{status_timeout:g} s): the arm stopped, faulted or was killed")
                break
    except KeyboardInterrupt:
        status, message = RunStatus.INTERRUPTED, f"interrupted (Ctrl-C) at t = {(control.tick or 0) * control.h:.4g} s"
    return status, message, time.perf_counter() - begin
