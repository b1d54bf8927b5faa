"""The arm driver's one Python block: the lost-command policy, the expiry, the low-pass, the rate limit and the guard
(the brake, gravity compensation) in one compiled call a tick (``laws.driver_kernel.driver_pass``)."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from afofc_drake.laws import driver_kernel, kernel_cache
from afofc_drake.laws.driver_kernel import DriverLaw, memory_size


class DriverTick(LeafSystem):
    """What a torque-mode driver does to a command at each tick (libfranka, drake-franka-driver, drake-iiwa-driver),
    with no state of its own: its memory is its own output at the last tick, held by a ``ZeroOrderHold``
    (``diagrams.drivers.chain``), as the fused controller's is.

    Inputs ``command`` (n) [N m], the latest command received; ``arrived`` (1): 1 when it came this tick (in process
    always; in the arm, set by the arm process); ``state`` (2n) the plant's (q [rad], q' [rad/s]); ``fault`` (1): 1
    once the arm's watchdog latched (in process 0); [``gravity`` (n) [N m], g(q), with gravity compensation];
    ``held`` (n + 3n + 10): the output at the last tick (zeros before the first).
    Output ``torque_and_memory`` (n + 3n + 10): the torque to apply (n) [N m], then the memory for the next tick
    (``laws.driver_kernel``: the command in use (n), the low-pass' and the rate limit's last outputs (n each) [N m],
    the tick, the command's age [ticks], the ticks reused, stopped (a latch, then a count), expired, rate-limited
    (all, then at t >= count_after), braked and dropped).
    Its output depends on its inputs only, not on the time: the tick is counted in the memory.
    """

    def __init__(self, *, law: DriverLaw, num_joints: int, gravity_compensation: bool):
        super().__init__()
        n = self.n = num_joints
        self.law = law
        self.size = n + memory_size(n)
        kernel_cache.load(kernel_cache.warm_call(driver_kernel.driver_pass))
        self._pass = kernel_cache.compiled(driver_kernel.driver_pass)
        self._no_gravity = np.zeros(n)
        self.command_port = self.DeclareVectorInputPort("command", n)
        self.arrived_port = self.DeclareVectorInputPort("arrived", 1)
        self.state_port = self.DeclareVectorInputPort("state", 2 * n)
        self.fault_port = self.DeclareVectorInputPort("fault", 1)
        self.gravity_port = self.DeclareVectorInputPort("gravity", n) if gravity_compensation else None
        self.held_port = self.DeclareVectorInputPort("held", self.size)
        ports = [self.command_port, self.arrived_port, self.state_port, self.fault_port, self.held_port]
        if self.gravity_port is not None:
            ports.append(self.gravity_port)
        self.DeclareVectorOutputPort("torque_and_memory", self.size, self._calc,
                                     prerequisites_of_calc={port.ticket() for port in ports})

    def _calc(self, context, output) -> None:
        gravity = self.gravity_port.Eval(context) if self.gravity_port is not None else self._no_gravity
        self._pass(output.get_mutable_value(), self.held_port.Eval(context), self.command_port.Eval(context),
                   self.arrived_port.Eval(context), self.state_port.Eval(context), self.fault_port.Eval(context),
                   gravity, self.law)
