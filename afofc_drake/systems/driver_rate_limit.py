"""The torque-rate limiter: libfranka's limitRate on the commanded torque (1000 N m/s on the Panda)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from afofc_drake.laws.driver import rate_limited


class TorqueRateLimiter(LeafSystem):
    """Input ``command`` (n) [N m]. Discrete state (every ``period``): the last output (n) [N m] (zero at the start,
    as a driver's last command), the ticks at which the limit acted, and those of them at t >= ``count_after`` [s]
    (the start transient left out).
    Output ``torque`` (n) [N m]: ``laws.driver.rate_limited(command, last, torque_rate_limit period)``."""

    def __init__(self, num_joints: int, period: float, torque_rate_limit: float, count_after: float = 1.0):
        super().__init__()
        self.n, self.max_step, self.count_after = num_joints, torque_rate_limit * period, count_after
        self.command_port = self.DeclareVectorInputPort("command", num_joints)
        self.memory = self.DeclareDiscreteState(BasicVector(np.zeros(num_joints + 2)))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("torque", num_joints, self._torque)

    def _limited(self, context) -> tuple[np.ndarray, bool]:
        command = self.command_port.Eval(context)
        limited = rate_limited(command, context.get_discrete_state(self.memory).get_value()[:self.n], self.max_step)
        return limited, bool(np.any(limited != command))

    def _torque(self, context, output) -> None:
        output.SetFromVector(self._limited(context)[0])

    def _update(self, context, discrete_state) -> None:
        memory = context.get_discrete_state(self.memory).get_value()
        torque, acted = self._limited(context)
        late = acted and context.get_time() >= self.count_after - 1e-12
        discrete_state.get_mutable_vector(self.memory).SetFromVector(
            np.concatenate([torque, [memory[self.n] + acted, memory[self.n + 1] + late]]))

    def counts(self, context) -> tuple[int, int]:
        """(ticks the limit acted, those at t >= count_after) so far in ``context`` (this system's)."""
        memory = context.get_discrete_state(self.memory).get_value()
        return int(memory[self.n]), int(memory[self.n + 1])
