"""``afofc arm``: the simulated arm as hardware, paced by the wall clock or in lock-step with its controller.

Every tick k (t_k = k h): publish the status (the encoder's q at t_k, q', the torques), take the latest valid
command, check its age (the watchdog), and step the arm to t_k+1 with it. A command is accepted only if it decodes,
has num_joints torques, all finite, and names a tick that has come and is newer than the last one accepted; a torque
beyond the effort limit is clamped. Each rejection is counted by its reason, and never reaches the plant: the
accepted command is republished on the arm's own in-process bus, which is all the diagram's subscriber hears.

Before its first command the arm holds t = 0 and republishes that status (the start guard, as the iiwa driver
waits for its controller). A fault (watchdog: the latest command is older than ``driver.watchdog_age``) zeroes the
command and brakes the joints (the driver's guard, ``laws.driver_kernel``) for ``driver.brake_time``, then the arm
stops with the fault's exit code (``FAULT_EXIT_CODES``).
"""

from __future__ import annotations

import sys
import time

import numpy as np
from pydrake.lcm import DrakeLcm

from afofc_drake.hardware.lcm_common import Inbox, tick_of
from afofc_drake.hardware.lcm_wire import CommandScreen
from afofc_drake.hardware.realtime import realtime_loop, request_realtime
from afofc_drake.loop.arm import ArmLoop, make_arm_diagram
from afofc_drake.models import plant_effort_limits
from afofc_drake.scenario import Scenario
from afofc_drake.simulation.finish import PlantLimits, finish_run
from afofc_drake.simulation.logs import collect_arrays
from afofc_drake.simulation.outcome import ArmFault, Metrics, Outcome
from afofc_drake.simulation.simulator import make_simulator
from afofc_drake.simulation.status import RunStatus
from afofc_drake.simulation.timing import ArmTiming, TimingHistogram

FAULT_EXIT_CODES = {"watchdog": 3, "no_controller": 4, "lost_commands": 5}  # the arm's exit code names its fault
REJECTIONS = ("undecodable", "wrong_num_joints", "not_finite", "future_tick", "stale")


class ArmProcess:
    """One arm: its diagram, simulator and the command bookkeeping; the pacing loops (``run_arm``) drive it."""

    def __init__(self, scenario: Scenario, lcm, log=None):
        self.scenario, self.lcm = scenario, lcm
        self.log = log or (lambda line: print(line, file=sys.stderr, flush=True))
        self.internal = DrakeLcm("memq://")  # the validated commands only
        self.loop: ArmLoop = make_arm_diagram(scenario, self.internal, lcm)
        self.h = scenario.sampling.period
        self.last_tick = round(scenario.duration / self.h)
        self.log_every = max(1, round(scenario.log_period / self.h))
        self.simulator = make_simulator(self.loop, scenario)
        self.context = self.simulator.get_mutable_context()
        self.fault_port = self.loop.diagram.GetInputPort("fault")
        self.fault_port.FixValue(self.context, [0.0])
        # Fixed once, written in place at every tick (no lookup by name, no new value a tick).
        self.arrived = self.loop.fix_arrived(self.context)
        self.simulator.Initialize()
        loop = self.loop
        self.publisher = loop.subsystem("status_publisher")
        self.publisher_context = self.publisher.GetMyContextFromRoot(self.context)
        self.subscriber = loop.subsystem("command_subscriber")
        self.subscriber_context = self.subscriber.GetMyMutableContextFromRoot(self.context)
        self.logger_context = loop.logger.GetMyContextFromRoot(self.context)
        # Room for every log entry of the run: a full log grows by copying itself, within the tick that fills it.
        loop.logger.GetMutableLog(self.logger_context).Reserve(self.last_tick // self.log_every + 2)
        # The torque the plant receives at every tick, whatever the log period (the smoothness metrics read it, as
        # the in-process loop's "torque_log"): the logger's own input, evaluated where the logger records.
        stack = loop.subsystem("logged_signals")
        self.applied_port = stack.get_input_port(list(loop.logged_rows).index("tau_applied"))
        self.stack_context = stack.GetMyContextFromRoot(self.context)
        self.tau_tick = np.zeros((self.last_tick + 1, loop.num_joints))  # [N m] row k: tick k's applied torque
        self.driver = scenario.driver
        # Every command is judged as it comes (a queue of one would let a stream of bad ones push out a good one).
        self.screen = CommandScreen(self.driver, self.loop.num_joints)
        self.inbox = Inbox(lcm, self.driver.command_channel, self._on_command)
        self.k = 0
        self.accepted: tuple[int, bytes] | None = None  # (tick, message) the latest valid command, not yet fed
        self.applied_tick: int | None = None  # the tick of the command acting now
        self.rejected = dict.fromkeys(REJECTIONS, 0)
        self.late = 0  # valid commands that came after their own tick had passed
        self.clamped = 0  # commands with a torque beyond the effort limit (clamped)
        self.missed = 0  # ticks whose own command had not come when the tick was applied
        # Per tick (row = tick), preallocated: what a driver block will read (issue 44.2: the driver chain's lost-
        # command policy and expiry). ``fresh[k]``: a valid command newer than the one acting came for tick k (fed at
        # k); ``age_ticks[k]``: the acting command's age [ticks] at k (0: its own). ``command_fresh`` and
        # ``command_age`` [s] are tick k's, for a block input.
        self.fresh = np.zeros(self.last_tick + 1, dtype=bool)
        self.age_ticks = np.zeros(self.last_tick + 1, dtype=np.int64)
        self.command_fresh, self.command_age = False, 0.0
        self.applied_ticks = 0  # how many ticks apply() has run (the rows of fresh and age_ticks filled)
        # [s] realtime: when each tick's own command came, after its tick's start (the round trip status -> command)
        self.latency = np.full(self.last_tick + 1, np.nan)
        self.begin: float | None = None  # realtime: the wall time [s] of tick 0 (moved forward at each slip)
        self.realtime = None  # realtime.RealtimeSetup: what the loop asked of the system and got
        self.overruns = 0  # realtime: ticks whose work ended more than half a tick after the next tick's time
        self.slipped = 0.0  # [s] realtime: how far the arm's clock slipped at its overruns, in all
        self.fault: str | None = None
        self.fault_tick: int | None = None  # the tick at which the fault latched
        self.message = ""
        self.wall = 0.0

    # The message side.
    def _on_command(self, data: bytes) -> None:
        # A flood must be judged faster than it comes: no decode for what has not the type's fingerprint, nor for a
        # command of the valid length and sizes (lcm_wire.CommandScreen); the rest goes through the type's decode.
        message = None
        if not data.startswith(self.screen.fingerprint):
            self.rejected["undecodable"] += 1
            return
        fast = self.screen.read(data)
        if fast is not None:
            utime, tau = fast
        else:
            try:
                message = self.driver.COMMAND_TYPE.decode(data)
            except Exception:  # noqa: BLE001 (any bytes may arrive: a bad message is counted, never raised)
                self.rejected["undecodable"] += 1
                return
            utime, tau, sizes_ok = self.driver.command_fields(message, self.loop.num_joints)
            if not sizes_ok:
                self.rejected["wrong_num_joints"] += 1
                return
        if not np.all(np.isfinite(tau)):
            self.rejected["not_finite"] += 1
            return
        tick = tick_of(utime, self.h)
        newest = self.accepted[0] if self.accepted is not None else self.applied_tick
        if tick > self.k:
            self.rejected["future_tick"] += 1
            return
        if newest is not None and tick <= newest:
            self.rejected["stale"] += 1
            return
        if tick < self.k:
            self.late += 1
        elif self.begin is not None:
            self.latency[tick] = time.perf_counter() - (self.begin + tick * self.h)
        limit = self.loop.effort_limits
        clamped = np.clip(tau, -limit, limit)
        if np.any(clamped != tau):
            self.clamped += 1
            message = self._with_torque(message or self.driver.COMMAND_TYPE.decode(data), clamped)
            data = message.encode()
        self.accepted = (tick, data)

    def _with_torque(self, message, tau: np.ndarray):
        message.joint_torque = list(tau)
        return message

    def has_own_command(self) -> bool:
        return self.accepted is not None and self.accepted[0] == self.k

    def wait_for_command(self, seconds: float, any_tick: bool = False) -> bool:
        """Handle messages until this tick's command (``any_tick``: any valid one) has come, or ``seconds``. It
        blocks in the inbox's wait (woken by a message) rather than polling: the controller may need the core."""
        end = time.perf_counter() + seconds
        while True:
            if self.has_own_command() or (any_tick and self.accepted is not None):
                return True
            remaining = end - time.perf_counter()
            self.inbox.handle(max(0.0, remaining))
            if remaining <= 0:
                return self.has_own_command() or (any_tick and self.accepted is not None)

    # The tick.
    def publish_status(self) -> None:
        self.publisher.ForcedPublish(self.publisher_context)

    def apply(self) -> None:
        """Feed the latest valid command to the diagram, check its age, log the tick."""
        self.command_fresh = self.accepted is not None
        if self.arrived is not None:  # the driver's lost-command policy
            self.arrived.GetMutableData().get_mutable_value().SetAtIndex(0, float(self.command_fresh))
        if self.accepted is not None:
            tick, data = self.accepted
            self.internal.Publish(self.driver.command_channel, data)
            self.internal.HandleSubscriptions(0)
            # The subscriber takes the message into its state now, not at the next step's events (which would
            # hide a tick of delay).
            self.subscriber.ExecuteForcedEvents(self.subscriber_context, publish=False)
            self.applied_tick, self.accepted = tick, None
        age = self.k - self.applied_tick
        self.command_age = age * self.h
        self.fresh[self.k], self.age_ticks[self.k] = self.command_fresh, age
        self.applied_ticks += 1
        if age > 0:
            self.missed += 1
        if self.fault is None and age * self.h > self.driver.watchdog_age * (1 + 1e-9):
            self.latch("watchdog", f"the latest command is for tick {self.applied_tick} (t = "
                                   f"{self.applied_tick * self.h:.4g} s), {age} ticks = {age * self.h * 1e3:.4g} ms "
                                   f"old > driver.watchdog_age = {self.driver.watchdog_age * 1e3:g} ms")
        if self.fault is None and self.loop.driver_stopped(self.context):
            self.latch("lost_commands", "the driver stopped (driver.lost_command_limit in a row without a command)")
        self.record()

    def record(self) -> None:
        self.tau_tick[self.k] = self.applied_port.Eval(self.stack_context)
        if self.k % self.log_every == 0:
            self.loop.logger.ForcedPublish(self.logger_context)

    def latch(self, fault: str, why: str) -> None:
        self.fault, self.fault_tick = fault, self.k
        self.fault_port.FixValue(self.context, [1.0])
        self.message = f"fault at t = {self.k * self.h:.4g} s (tick {self.k}): {fault}: {why}"
        self.log(f"arm: {self.message}; zero torque and the brake for {self.driver.brake_time:g} s")

    def advance(self) -> None:
        self.k += 1
        self.simulator.AdvanceTo(self.k * self.h)

    def step(self, wait, watch=None, watch_every: int = 1) -> bool:
        """One tick of the arm, the one tick loop of every pace: ``wait()`` for this tick's command, apply it (and
        hand the arm to ``watch`` every ``watch_every`` ticks), then step to the next tick; False once the run is
        over (its last tick applied, or a fault), not stepped. The status of the next tick is the caller's."""
        wait()
        self.apply()
        if watch is not None and self.k % watch_every == 0:
            self.show(watch)
        if self.fault is not None or self.k >= self.last_tick:
            return False
        self.advance()
        return True

    def brake(self, realtime: bool) -> None:
        """Hold the brake for ``driver.brake_time``, still publishing the status every tick."""
        start = time.perf_counter()
        for i in range(round(self.driver.brake_time / self.h)):
            if self.k >= self.last_tick:
                return
            self.advance()
            self.publish_status()
            self.inbox.handle(0)  # commands still come, and are still never applied
            self.accepted = None
            self.record()
            if realtime:
                _sleep_until(start + (i + 1) * self.h)

    def show(self, watch) -> None:
        """Hand the plant's q and the reference's q_desired at this tick to ``watch``."""
        plant, q_desired = self.loop.subsystem("plant"), self.loop.q_desired
        watch(plant.GetPositions(plant.GetMyContextFromRoot(self.context)),
              q_desired.Eval(q_desired.get_system().GetMyContextFromRoot(self.context)))

    # The result.
    def timing(self) -> ArmTiming:
        ages = self.age_ticks[:self.applied_ticks]
        ticks = int(ages.size)
        fresh = self.fresh[:self.applied_ticks]
        return ArmTiming(
            ticks=ticks,
            command_age_ticks={str(a): int(c) for a, c in zip(*np.unique(ages, return_counts=True))},
            command_age_max_ticks=int(ages.max()) if ticks else None,
            missed_commands=self.missed, missed_share=self.missed / ticks if ticks else 0.0,
            late_commands=self.late, rejected_commands=dict(self.rejected),
            # As libfranka counts them: a tick with no fresh command reuses the last (lost); it stops after 20 lost
            # in a row (communication_constraints_violation).
            lost_commands=int(ticks - fresh.sum()), longest_lost_run=_longest_run(~fresh),
            command_latency=TimingHistogram.of(self.latency[~np.isnan(self.latency)]),
            realtime=self.realtime,
            clamped_commands=self.clamped,
            rate_limited_ticks=self.loop.driver_counts(self.context).rate_limited_ticks,
            tick_overruns=self.overruns,
            clock_slip=self.slipped,
        )

    def result(self, pace: str) -> Outcome:
        arrays = collect_arrays(self.loop, self.context)
        if arrays["t"].size:  # every tick recorded so far (the start guard records tick 0 only)
            arrays["t_tick"] = np.arange(self.k + 1) * self.h
            arrays["tau_tick"] = self.tau_tick[:self.k + 1].copy()
        t_end = self.k * self.h
        facts = Metrics(t_end=t_end, feedback=self.scenario.feedback, process="arm", pace=pace,
                        real_time_factor=t_end / self.wall if self.wall else float("nan"),
                        integrator={"num_steps_taken": self.k}, timing=self.timing(),
                        joint_torque_bound=self.loop.effort_limits.tolist(),
                        driver=self.loop.driver_counts(self.context),
                        arm=ArmFault(self.fault, self.fault_tick, self.applied_tick))
        # The torque it applied at every tick, as the in-process loop's tick logger reads it (not the log's).
        plant = self.loop.subsystem("plant")
        limits = PlantLimits(self.loop.effort_limits, plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits(),
                             plant_effort_limits(self.scenario.plant))
        status = RunStatus.OK if self.fault is None else RunStatus.FAULT
        return finish_run(self.scenario, arrays, status, self.message, self.wall, facts, limits)


def _longest_run(flags: np.ndarray) -> int:
    """The longest run of True in ``flags``."""
    if not flags.any():
        return 0
    edges = np.flatnonzero(np.diff(np.concatenate([[0], flags.astype(np.int8), [0]])))
    return int((edges[1::2] - edges[::2]).max())


def _sleep_until(wall: float) -> None:
    remaining = wall - time.perf_counter()
    if remaining > 0:
        time.sleep(remaining)


def run_arm(scenario: Scenario, lcm, pace: str = "lockstep", start_timeout: float = 30.0,
            lockstep_wait: float = 1.0, log=None, watch=None, watch_period: float = 0.04,
            priority: int | None = None, cpu: int | None = None) -> Outcome:
    """Run the arm to ``scenario.duration`` (or a fault). ``lockstep``: each tick waits for its own command (up to
    ``lockstep_wait`` [s] of wall time, after which it goes on with the latest, and the watchdog counts); ``realtime``:
    tick k starts at wall time k h, and its command must come within the tick. ``watch(q, q_desired)`` (a live view)
    is called every ``watch_period`` [s] of the arm's time. ``priority`` (realtime only): SCHED_FIFO at it, locked
    memory and ``cpu`` for the run (``realtime.request_realtime``; what was granted is logged and in the result),
    and the garbage collector off for the loop."""
    arm = ArmProcess(scenario, lcm, log)
    if pace == "realtime" and priority is not None:
        arm.realtime = request_realtime(priority, cpu)
    with realtime_loop(arm.realtime, arm.log, "arm"):
        _run_arm(arm, scenario, pace, start_timeout, lockstep_wait, watch, watch_period)
    return arm.result(pace)


def _run_arm(arm: ArmProcess, scenario: Scenario, pace: str, start_timeout: float, lockstep_wait: float, watch,
             watch_period: float) -> None:
    realtime = pace == "realtime"
    arm.log(f"arm: {scenario.driver.status_channel} -> / <- {scenario.driver.command_channel}, "
            f"{arm.loop.num_joints} joints, {pace}; waiting for the first command ...")
    # The start guard: the status of t = 0 until a controller answers.
    start = time.perf_counter()
    while not arm.has_own_command():
        arm.publish_status()
        if arm.wait_for_command(0.05 if not realtime else arm.h):
            break
        if time.perf_counter() - start > start_timeout:
            arm.fault, arm.message = "no_controller", (f"no valid command on {scenario.driver.command_channel} "
                                                       f"within {start_timeout:g} s")
            arm.log(f"arm: {arm.message}")
            arm.record()
            return
    watch_every = max(1, round(watch_period / arm.h))
    started = begin = time.perf_counter()  # begin: tick 0 on the arm's clock, which slips forward at an overrun
    if realtime:
        arm.begin = begin

    def wait() -> None:  # for this tick's command: realtime, until 0.9 of the tick has gone (the clock's begin)
        if realtime:
            due = begin + arm.k * arm.h
            arm.wait_for_command(max(0.0, due + 0.9 * arm.h - time.perf_counter()))
        elif not arm.has_own_command():
            arm.wait_for_command(lockstep_wait)

    try:
        while arm.step(wait, watch, watch_every):
            if realtime:
                behind = time.perf_counter() - (begin + arm.k * arm.h)
                if behind > 0.5 * arm.h:
                    # The arm's own process was held (the host's stall): a real arm's clock is not, so its clock
                    # slips to now rather than run the ticks it missed back to back, each without its command.
                    arm.overruns += 1
                    arm.slipped += behind
                    begin += behind
                    arm.begin = begin
                _sleep_until(begin + arm.k * arm.h)
            arm.publish_status()
        if arm.fault is not None:
            arm.brake(realtime)
    finally:
        arm.wall = time.perf_counter() - started  # the slips included: the wall time the run took
