"""The driver's behaviours as one block between a torque command and the actuation: the same block in the in-process
loop (after the controller's torque) and in ``afofc arm`` (after the command receiver).

    command ─► driver_tick ─► driver_torque ─► torque
    arrived ─►   ▲ │ (the lost-command policy, expiry, low-pass, rate limit, the guard: brake, + g(q))
    state, fault ┘ └─► driver_memory (a ZeroOrderHold of its output at the tick) ─► held
    gravity_compensation (g(q)) ─►

``driver_tick`` (``systems.driver_tick``) runs libfranka's and drake-franka-driver's (or drake-iiwa-driver's) tick in
one compiled call (``laws.driver_kernel.driver_pass``): a tick without a fresh command reuses the last, and stops the
arm after ``lost_command_limit`` in a row or a command older than ``watchdog_age``; a command older than
``command_expiry`` gives way to damping; the first-order low-pass (none at cut-off 0); the rate limit (none at .inf);
the brake when stopped or faulted; g(q) (``InverseDynamics`` in gravity-compensation mode on a model of the plant).
Its memory is its own output held a tick by ``driver_memory``, and ``driver_torque`` (a ``Selector``) takes the
torque out of it. ``driver.command_loss`` drops a seeded share of commands in the same pass. In process a command
arrives at every tick; in the arm the arm process says, at each tick, whether a valid one came (input ``arrived``).
``!Direct`` builds nothing in process, and in the arm the guard alone (the watchdog's brake).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import DiagramBuilder, InputPort, OutputPort
from pydrake.systems.primitives import ConstantVectorSource, PassThrough, ZeroOrderHold

from afofc_drake.diagrams.concatenation import add_split
from afofc_drake.diagrams.drivers.common import DriverBehaviours, DriverSettings
from afofc_drake.laws import driver_kernel
from afofc_drake.laws.driver_kernel import DriverLawSettings, command_loss_mask, driver_law
from afofc_drake.systems.driver_tick import DriverTick

COUNT_AFTER = 1.0  # [s] the rate limiter's late count starts here: the start transient (torque from 0) left out


@dataclasses.dataclass
class DriverCounts:
    """The ticks at which each of the driver's limiters acted (``metrics.json``: a ``driver`` mapping; a study's
    CSV: ``driver_<field>``). The low-pass acts at every tick and is not counted."""

    rate_limited_ticks: int  # the rate limit changed the command
    rate_limited_ticks_after_1s: int  # the same at t >= 1 s
    reused_ticks: int  # no fresh command: the last one was applied again (lost commands)
    dropped_ticks: int  # of those, the commands ``driver.command_loss`` dropped
    expired_ticks: int  # the command was older than command_expiry: damping instead
    braked_ticks: int  # stopped (lost_command_limit, the watchdog) or faulted: the brake
    ticks: int  # the ticks counted (those stepped)


@dataclasses.dataclass
class DriverChain:
    """The driver's blocks in a diagram. ``torque``: what goes on to the actuation; ``arrived``: the input the arm
    process sets at each tick (None in process, where one arrives at every tick); ``fault``: the guard's fault
    input (the arm exports it; in process it is 0); ``tick``: the driver's block, ``memory``: its hold."""

    torque: OutputPort
    fault: InputPort
    tick: DriverTick
    memory: ZeroOrderHold
    period: float
    arrived: InputPort | None = None
    gravity_model: MultibodyPlant | None = None  # kept alive for the gravity compensation

    def _held(self, root_context) -> np.ndarray:
        return self.memory.GetMyContextFromRoot(root_context).get_discrete_state(0).get_value()

    def counts(self, root_context) -> DriverCounts:
        """The counts so far in ``root_context`` (those of the ticks stepped)."""
        held = self._held(root_context)

        def count(index: int) -> int:
            return int(driver_kernel.memory_scalar(held, self.tick.n, index))

        k = driver_kernel
        return DriverCounts(
            rate_limited_ticks=count(k.ACTED), rate_limited_ticks_after_1s=count(k.LATE), reused_ticks=count(k.REUSED),
            dropped_ticks=count(k.DROPPED), expired_ticks=count(k.EXPIRED), braked_ticks=count(k.BRAKED),
            ticks=round(root_context.get_time() / self.period))

    def stopped(self, root_context) -> bool:
        """Whether the lost-command policy stops the arm at this tick."""
        out = self.tick.get_output_port().Eval(self.tick.GetMyContextFromRoot(root_context))
        return driver_kernel.stopped(out, self.tick.n)


def add_driver_chain(*, config: DriverSettings, builder: DiagramBuilder, tau: OutputPort, state: OutputPort,
                     period: float, duration: float, gravity_model: MultibodyPlant | None, in_arm: bool
                     ) -> DriverChain | None:
    """The chain of ``config`` (a validated driver) fed by ``tau`` (n) [N m], reading the plant's ``state`` (2n);
    ``gravity_model``: a plant model for g(q) (needed with gravity compensation); ``in_arm``: for ``afofc arm``
    (an ``arrived`` input; ``!Direct`` gets its guard). Returns None in process for ``!Direct``: the torque passes
    unchanged."""
    behaves = isinstance(config, DriverBehaviours)
    if not behaves and not in_arm:
        return None
    add = builder.AddNamedSystem
    n = tau.size()
    if behaves:
        settings = DriverLawSettings(lost_command_limit=config.lost_command_limit, watchdog_age=config.watchdog_age,
                                     command_expiry=config.command_expiry, damping=config.brake_damping,
                                     low_pass_cutoff=config.low_pass_cutoff,
                                     torque_rate_limit=config.torque_rate_limit, count_after=COUNT_AFTER)
        loss = command_loss_mask(config.command_loss.share, config.command_loss.seed, round(duration / period) + 1)
        law = driver_law(settings, period=period, loss=loss)
    else:
        law = driver_law(DriverLawSettings(behaves=False, damping=config.brake_damping), period=period)
    tick = add("driver_tick", DriverTick(law=law, num_joints=n, gravity_compensation=config.gravity_compensation))
    memory = add("driver_memory", ZeroOrderHold(period, tick.size))
    builder.Connect(tick.get_output_port(), memory.get_input_port())
    builder.Connect(memory.get_output_port(), tick.held_port)
    builder.Connect(tau, tick.command_port)
    builder.Connect(state, tick.state_port)
    torque = add_split(builder=builder, name="driver_torque", sizes=[n], size=tick.size)  # the torque, first
    builder.Connect(tick.get_output_port(), torque.get_input_port())
    chain = DriverChain(torque=torque.get_output_port(), fault=tick.fault_port, tick=tick, memory=memory,
                        period=period)
    if in_arm and behaves:  # 0 until the arm process sets it (a PassThrough's output when its input is not)
        arrived = add("driver_arrived", PassThrough([0.0]))
        chain.arrived = arrived.get_input_port()
    else:
        arrived = add("driver_arrived", ConstantVectorSource([1.0]))
    builder.Connect(arrived.get_output_port(), tick.arrived_port)
    if not in_arm:
        builder.Connect(add("driver_no_fault", ConstantVectorSource([0.0])).get_output_port(), tick.fault_port)
    if config.gravity_compensation:  # as SimIiwaDriver: InverseDynamics in gravity-compensation mode on a model
        assert gravity_model is not None, "gravity compensation needs a model of the plant"
        chain.gravity_model = gravity_model
        gravity = add("gravity_compensation", InverseDynamics(
            plant=gravity_model, mode=InverseDynamics.InverseDynamicsMode.kGravityCompensation))
        builder.Connect(state, gravity.get_input_port_estimated_state())
        builder.Connect(gravity.get_output_port_generalized_force(), tick.gravity_port)
    return chain

