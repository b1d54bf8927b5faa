"""The driver's behaviours as one chain of blocks, between a torque command and the actuation: the same blocks in
the in-process loop (after the controller's torque) and in ``afofc arm`` (after the command receiver).

    command ─► lost_command ─► expiry ─► low_pass ─► rate_limit ─► driver_guard (+ g(q), or the brake) ─► torque
                 ▲ fresh          ▲ age, state                        ▲ fault, stop, state, gravity
    [command_loss ◄─ arrived]

``lost_command`` (``systems.driver_lost_command``): a tick without a fresh command reuses the last, and stops the
arm after ``lost_command_limit`` in a row or a command older than ``watchdog_age``; ``expiry``
(``systems.driver_expiry``): a command older than ``command_expiry`` gives way to damping; ``low_pass``: a discrete
``LinearSystem`` (libfranka's first-order filter, ``laws.driver.low_pass_matrices``; none at cut-off 0);
``rate_limit`` (``systems.driver_rate_limit``; none at .inf); ``driver_guard`` (``systems.driver_guard``): g(q)
(``InverseDynamics`` in gravity-compensation mode on a model of the plant) and the brake. ``command_loss``
(``systems.driver_command_loss``) drops a seeded share of commands (``driver.command_loss``). In process a command
arrives at every tick; in the arm the arm process says, at each tick, whether a valid one came (input
``arrived``). ``!Direct`` builds nothing in process, and in the arm only the guard (the watchdog's brake).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import DiagramBuilder, InputPort, OutputPort
from pydrake.systems.primitives import ConstantVectorSource, LinearSystem

from afofc_drake.diagrams.drivers.common import DriverBehaviours, DriverSettings
from afofc_drake.laws.driver import low_pass_matrices
from afofc_drake.systems.driver_command_loss import CommandLoss
from afofc_drake.systems.driver_expiry import CommandExpiry
from afofc_drake.systems.driver_guard import DriverGuard
from afofc_drake.systems.driver_lost_command import LostCommandPolicy
from afofc_drake.systems.driver_rate_limit import TorqueRateLimiter

COUNT_AFTER = 1.0  # [s] the rate limiter's late count starts here: the start transient (torque from 0) left out


@dataclasses.dataclass
class DriverCounts:
    """The ticks at which each of the driver's limiters acted (``metrics.json``: ``driver_<field>``). The low-pass
    acts at every tick and is not counted."""

    rate_limited_ticks: int  # the rate limit changed the command
    rate_limited_ticks_after_1s: int  # the same at t >= 1 s
    reused_ticks: int  # no fresh command: the last one was applied again (lost commands)
    dropped_ticks: int  # of those, the commands ``driver.command_loss`` dropped
    expired_ticks: int  # the command was older than command_expiry: damping instead
    braked_ticks: int  # stopped (lost_command_limit, the watchdog) or faulted: the brake
    ticks: int  # the ticks counted (those stepped)


@dataclasses.dataclass
class DriverChain:
    """The chain's blocks in a diagram. ``torque``: what goes on to the actuation; ``arrived``: the input the arm
    process sets at each tick (None in process, where one arrives at every tick); ``fault``: the guard's fault
    input (the arm exports it; in process it is 0)."""

    torque: OutputPort
    fault: InputPort
    arrived: InputPort | None = None
    period: float = 0.0
    guard: DriverGuard | None = None
    lost: LostCommandPolicy | None = None
    expiry: CommandExpiry | None = None
    rate_limit: TorqueRateLimiter | None = None
    loss: CommandLoss | None = None
    gravity_model: MultibodyPlant | None = None  # kept alive for the gravity compensation

    def counts(self, root_context) -> DriverCounts:
        """The counts so far in ``root_context``."""
        def mine(system):
            return system.GetMyContextFromRoot(root_context)

        rate = self.rate_limit.counts(mine(self.rate_limit)) if self.rate_limit else (0, 0)
        reused = self.lost.counts(mine(self.lost))[0] if self.lost else 0
        t = root_context.get_time()
        return DriverCounts(
            rate_limited_ticks=rate[0], rate_limited_ticks_after_1s=rate[1], reused_ticks=reused,
            dropped_ticks=self.loss.dropped_ticks(t) if self.loss else 0,
            expired_ticks=self.expiry.expired_ticks(mine(self.expiry)) if self.expiry else 0,
            braked_ticks=self.guard.braked_ticks(mine(self.guard)), ticks=round(t / self.period))

    def stopped(self, root_context) -> bool:
        """Whether the lost-command policy has stopped the arm at this tick."""
        return self.lost is not None and self.lost.GetOutputPort("stop").Eval(
            self.lost.GetMyContextFromRoot(root_context))[0] > 0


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
    chain = DriverChain(torque=tau, fault=None, period=period)  # fault set below
    command = tau
    if behaves:
        if in_arm:
            arrived = add("driver_arrived", _Passthrough1())
            chain.arrived, fresh = arrived.get_input_port(), arrived.get_output_port()
        else:
            fresh = add("driver_arrived", ConstantVectorSource([1.0])).get_output_port()
        if config.command_loss.share > 0:
            chain.loss = add("driver_command_loss", CommandLoss(period, duration, config.command_loss.share,
                                                                config.command_loss.seed))
            builder.Connect(fresh, chain.loss.arrived_port)
            fresh = chain.loss.get_output_port()
        chain.lost = add("driver_lost_command", LostCommandPolicy(n, period, config.lost_command_limit,
                                                                  config.watchdog_age))
        builder.Connect(command, chain.lost.command_port)
        builder.Connect(fresh, chain.lost.fresh_port)
        command = chain.lost.GetOutputPort("command")
        if config.command_expiry > 0:
            chain.expiry = add("driver_expiry", CommandExpiry(n, period, config.command_expiry, config.brake_damping))
            builder.Connect(command, chain.expiry.command_port)
            builder.Connect(chain.lost.GetOutputPort("age"), chain.expiry.age_port)
            builder.Connect(state, chain.expiry.state_port)
            command = chain.expiry.get_output_port()
        if config.low_pass_cutoff > 0:
            low_pass = add("driver_low_pass", LinearSystem(*low_pass_matrices(config.low_pass_cutoff, n, period),
                                                           period))
            builder.Connect(command, low_pass.get_input_port())
            command = low_pass.get_output_port()
        if np.isfinite(config.torque_rate_limit):
            chain.rate_limit = add("driver_rate_limit", TorqueRateLimiter(n, period, config.torque_rate_limit,
                                                                          COUNT_AFTER))
            builder.Connect(command, chain.rate_limit.command_port)
            command = chain.rate_limit.get_output_port()
    chain.guard = guard = add("driver_guard", DriverGuard(n, period, config.gravity_compensation,
                                                          config.brake_damping))
    builder.Connect(command, guard.command_port)
    builder.Connect(state, guard.state_port)
    if chain.lost is not None:
        builder.Connect(chain.lost.GetOutputPort("stop"), guard.stop_port)
    else:
        builder.Connect(add("driver_no_stop", ConstantVectorSource([0.0])).get_output_port(), guard.stop_port)
    chain.fault = guard.fault_port
    if not in_arm:
        builder.Connect(add("driver_no_fault", ConstantVectorSource([0.0])).get_output_port(), guard.fault_port)
    if config.gravity_compensation:  # as SimIiwaDriver: InverseDynamics in gravity-compensation mode on a model
        assert gravity_model is not None, "gravity compensation needs a model of the plant"
        chain.gravity_model = gravity_model
        gravity = add("gravity_compensation", InverseDynamics(
            plant=gravity_model, mode=InverseDynamics.InverseDynamicsMode.kGravityCompensation))
        builder.Connect(state, gravity.get_input_port_estimated_state())
        builder.Connect(gravity.get_output_port_generalized_force(), guard.gravity_port)
    chain.torque = guard.get_output_port()
    return chain


def _Passthrough1():
    """The arm's ``arrived`` input (1), exported by the arm's diagram and set by its process at each tick."""
    from pydrake.systems.primitives import PassThrough

    return PassThrough(1)
