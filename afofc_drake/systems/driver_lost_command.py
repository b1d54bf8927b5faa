"""The lost-command policy: a tick without a fresh command reuses the last one (libfranka), and the arm stops after
too many in a row or a command too old (libfranka's 20 lost in a row; the arm's watchdog)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from afofc_drake.laws.driver import command_age, stopped


class LostCommandPolicy(LeafSystem):
    """Inputs ``command`` (n) [N m], the latest command as received; ``fresh`` (1), 1 when it is new this tick.
    Discrete state (every ``period``): the command in use (n) [N m] (zero before the first), its age [ticks], the
    ticks at which a lost command was replaced by the last one, the ticks stopped.
    Outputs ``command`` (n) [N m]: the input when fresh, else the last fresh one; ``age`` (1) [ticks]
    (``laws.driver.command_age``); ``stop`` (1): 1 once ``laws.driver.stopped`` (lost_command_limit in a row, or
    older than watchdog_age) has held at a tick (latched)."""

    def __init__(self, num_joints: int, period: float, lost_command_limit: int, watchdog_age: float):
        super().__init__()
        n = self.n = num_joints
        self.period, self.limit, self.watchdog_age = period, lost_command_limit, watchdog_age
        self.command_port = self.DeclareVectorInputPort("command", n)
        self.fresh_port = self.DeclareVectorInputPort("fresh", 1)
        # [command (n), age, reused, stopped latch, stopped ticks]
        self.memory = self.DeclareDiscreteState(BasicVector(np.zeros(n + 4)))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("command", n, self._command)
        self.DeclareVectorOutputPort("age", 1, self._age)
        self.DeclareVectorOutputPort("stop", 1, self._stop)

    def _now(self, context) -> tuple[bool, int, np.ndarray]:
        memory = context.get_discrete_state(self.memory).get_value()
        fresh = self.fresh_port.Eval(context)[0] > 0
        age = command_age(fresh, int(memory[self.n]))
        return fresh, age, memory

    def _command(self, context, output) -> None:
        fresh, _, memory = self._now(context)
        output.SetFromVector(self.command_port.Eval(context) if fresh else memory[:self.n])

    def _age(self, context, output) -> None:
        output.SetAtIndex(0, float(self._now(context)[1]))

    def _is_stopped(self, age: int, memory: np.ndarray) -> bool:
        return memory[self.n + 2] > 0 or stopped(age, self.period, self.limit, self.watchdog_age)

    def _stop(self, context, output) -> None:
        _, age, memory = self._now(context)
        output.SetAtIndex(0, float(self._is_stopped(age, memory)))

    def _update(self, context, discrete_state) -> None:
        fresh, age, memory = self._now(context)
        command = self.command_port.Eval(context) if fresh else memory[:self.n]
        stop = self._is_stopped(age, memory)
        discrete_state.get_mutable_vector(self.memory).SetFromVector(np.concatenate([
            command, [age, memory[self.n + 1] + (not fresh), float(stop), memory[self.n + 3] + stop]]))

    def counts(self, context) -> tuple[int, int]:
        """(ticks that reused the last command, ticks stopped) so far in ``context`` (this system's)."""
        memory = context.get_discrete_state(self.memory).get_value()
        return int(memory[self.n + 1]), int(memory[self.n + 3])
