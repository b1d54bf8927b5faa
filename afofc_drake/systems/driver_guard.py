"""The driver's last stage before the actuators: gravity compensation and the fault brake."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from afofc_drake.laws.driver import damping_torque, rate_limited  # noqa: F401 (rate_limited: its old home)


class DriverGuard(LeafSystem):
    """What a torque-mode driver adds to the command it applies, as drake-franka-driver and drake-iiwa-driver do.

    Inputs ``command`` (n) [N m], the command after the driver's other stages; ``state`` (2n) the plant's (q [rad],
    q' [rad/s]); ``fault`` (1) 0 or 1, set by the arm process when its watchdog latches (in process: 0);
    ``stop`` (1) 0 or 1, the lost-command policy's latch; [``gravity`` (n) [N m], g(q), with gravity
    compensation].
    Discrete state (every ``period``): the ticks braked.
    Output ``torque`` (n) [N m]: the command, or -brake_damping q' when faulted or stopped, plus g(q) with gravity
    compensation.
    """

    def __init__(self, num_joints: int, period: float, gravity_compensation: bool = False,
                 brake_damping: float = 0.0):
        super().__init__()
        n = num_joints
        self.n, self.damping = n, brake_damping
        self.command_port = self.DeclareVectorInputPort("command", n)
        self.state_port = self.DeclareVectorInputPort("state", 2 * n)
        self.fault_port = self.DeclareVectorInputPort("fault", 1)
        self.stop_port = self.DeclareVectorInputPort("stop", 1)
        self.gravity_port = self.DeclareVectorInputPort("gravity", n) if gravity_compensation else None
        self.memory = self.DeclareDiscreteState(BasicVector(np.zeros(1)))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("torque", n, self._torque)

    def _braking(self, context) -> bool:
        return self.fault_port.Eval(context)[0] > 0 or self.stop_port.Eval(context)[0] > 0

    def _torque(self, context, output) -> None:
        if self._braking(context):  # the command is gone; the driver still compensates gravity
            command = damping_torque(self.state_port.Eval(context)[self.n:], self.damping)
        else:
            command = self.command_port.Eval(context)
        if self.gravity_port is not None:
            command = command + self.gravity_port.Eval(context)
        output.SetFromVector(command)

    def _update(self, context, discrete_state) -> None:
        count = context.get_discrete_state(self.memory).get_value()[0]
        discrete_state.get_mutable_vector(self.memory).SetAtIndex(0, count + self._braking(context))

    def braked_ticks(self, context) -> int:
        """The ticks braked so far in ``context`` (this system's)."""
        return int(context.get_discrete_state(self.memory).get_value()[0])
