"""The driver's last stage before the actuators: the torque-rate limit, gravity compensation and the fault brake."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem


def rate_limited(command: np.ndarray, previous: np.ndarray, max_step: float) -> np.ndarray:
    """``command``, or ``previous`` moved toward it by at most ``max_step`` [N m] per joint: a joint within the
    limit keeps its command's own bits (no previous + (command - previous) rounding)."""
    step = command - previous
    return np.where(np.abs(step) <= max_step, command, previous + np.clip(step, -max_step, max_step))


class DriverGuard(LeafSystem):
    """What a torque-mode driver does to the commanded torque, as drake-franka-driver and drake-iiwa-driver do.

    Inputs ``command`` (n) [N m], the latest valid command; ``state`` (2n) the plant's (q [rad], q' [rad/s]);
    ``fault`` (1) 0 or 1, set by the arm process when its watchdog latches; [``gravity`` (n) [N m], g(q), with
    gravity compensation].
    Discrete state (with a rate limit, every ``period``): the last applied command (n) [N m] and the count of
    ticks at which the limit acted.
    Output ``torque`` (n) [N m]: the command (rate limited: at most ``torque_rate_limit`` ``period`` per tick), or
    -brake_damping q' when faulted, plus g(q) with gravity compensation.
    """

    def __init__(self, num_joints: int, period: float, torque_rate_limit: float = np.inf,
                 gravity_compensation: bool = False, brake_damping: float = 0.0):
        super().__init__()
        n = num_joints
        self.n, self.max_step, self.damping = n, torque_rate_limit * period, brake_damping
        self.command_port = self.DeclareVectorInputPort("command", n)
        self.state_port = self.DeclareVectorInputPort("state", 2 * n)
        self.fault_port = self.DeclareVectorInputPort("fault", 1)
        self.gravity_port = self.DeclareVectorInputPort("gravity", n) if gravity_compensation else None
        self.limited = np.isfinite(self.max_step)
        if self.limited:
            self.memory = self.DeclareDiscreteState(BasicVector(np.zeros(n + 1)))
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("torque", n, self._torque)

    def _command(self, context) -> tuple[np.ndarray, bool]:
        command = self.command_port.Eval(context)
        if not self.limited:
            return command, False
        previous = context.get_discrete_state(self.memory).get_value()[:self.n]
        limited = rate_limited(command, previous, self.max_step)
        return limited, bool(np.any(limited != command))

    def _torque(self, context, output) -> None:
        if self.fault_port.Eval(context)[0] > 0:  # the command is gone; the driver still compensates gravity
            command = -self.damping * self.state_port.Eval(context)[self.n:]
        else:
            command, _ = self._command(context)
        if self.gravity_port is not None:
            command = command + self.gravity_port.Eval(context)
        output.SetFromVector(command)

    def _update(self, context, discrete_state) -> None:
        memory = context.get_discrete_state(self.memory).get_value()
        command, acted = self._command(context)
        discrete_state.get_mutable_vector(self.memory).SetFromVector(np.append(command, memory[self.n] + acted))

    def rate_limited_ticks(self, context) -> int:
        """The ticks at which the rate limit acted, so far in ``context`` (this system's)."""
        return int(context.get_discrete_state(self.memory).get_value()[self.n]) if self.limited else 0
