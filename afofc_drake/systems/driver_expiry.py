"""The command's expiry: a command older than an age gives way to damping (and the driver's gravity
compensation), as drake-franka-driver (0.1 s) and drake-iiwa-driver (0.05 s) do."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from afofc_drake.laws.driver import damping_torque, expired


class CommandExpiry(LeafSystem):
    """Inputs ``command`` (n) [N m]; ``age`` (1) [ticks], the command's; ``state`` (2n) the plant's (q [rad],
    q' [rad/s]). Discrete state (every ``period``): the ticks at which the command had expired.
    Output ``command`` (n) [N m]: the input, or -damping q' when ``laws.driver.expired(age, period,
    command_expiry)``."""

    def __init__(self, num_joints: int, period: float, command_expiry: float, damping: float):
        super().__init__()
        self.n, self.period, self.expiry, self.damping = num_joints, period, command_expiry, damping
        self.command_port = self.DeclareVectorInputPort("command", num_joints)
        self.age_port = self.DeclareVectorInputPort("age", 1)
        self.state_port = self.DeclareVectorInputPort("state", 2 * num_joints)
        self.memory = self.DeclareDiscreteState(BasicVector(np.zeros(1)))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("command", num_joints, self._command)

    def _expired(self, context) -> bool:
        return expired(int(self.age_port.Eval(context)[0]), self.period, self.expiry)

    def _command(self, context, output) -> None:
        if self._expired(context):
            output.SetFromVector(damping_torque(self.state_port.Eval(context)[self.n:], self.damping))
        else:
            output.SetFromVector(self.command_port.Eval(context))

    def _update(self, context, discrete_state) -> None:
        count = context.get_discrete_state(self.memory).get_value()[0]
        discrete_state.get_mutable_vector(self.memory).SetAtIndex(0, count + self._expired(context))

    def expired_ticks(self, context) -> int:
        return int(context.get_discrete_state(self.memory).get_value()[0])
