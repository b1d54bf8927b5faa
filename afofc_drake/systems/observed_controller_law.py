"""The sampled output-feedback fuzzy controller's one Python block: the observer's step (eq. 13), the fuzzy law, the
robust term and the torque's assembly in one compiled call a tick."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from afofc_drake.laws import controller_kernel, kernel_cache
from afofc_drake.laws.kernel_records import Observer, workspace
from afofc_drake.systems.controller_law import law_parameters


class ObservedControllerLaw(LeafSystem):
    """``ControllerLaw`` with the sampled high-gain observer (eq. 13) folded in, for a sampled (h > 0) output-feedback
    loop: one Python call a tick, one input read and one compiled call (``laws.controller_kernel.observed_pass``: the
    observer's step, then ``controller_pass``'s arithmetic reading its e_hat), where the observer's ``LinearSystem``,
    ``position_error`` and the holds of Theta and theta_s were blocks of their own, each with an event a tick. The
    numbers are theirs to the last bit (the observer's products summed as Drake's LinearSystem sums them).

    Input ``signals`` (3 n + 9 n + R n + 1), concatenated by a C++ Selector (``controller_inputs``): ``q`` (n) [rad]
    (measured), ``x_desired`` (2n) = (q_d [rad], q_d' [rad/s]) and ``held`` (9 n + R n + 1): its own output at the last
    tick, as one ZeroOrderHold holds it, of which it reads the state: Theta (R n, column by column) [N m], theta_s (1)
    [N m] and the observer's z (2n; e_hat[k-1] for the exact ZOH step); no state of its own.
    Output ``torque_and_state`` (9 n + R n + 1): ``ControllerLaw``'s (tau, tau_d, tau_s (n each) [N m],
    x = (q, q_d' - e2_hat) (2n), Theta_next (R n), theta_s_next (1), one projected step each), then
    e_hat[k] = C z + D e1 (2n) [rad, rad/s] with e1 = q_d - q, and z_next = A z + B e1 (2n).
    ``observer``: the ``Observer`` record (A, B, C, D of the sampled eq. 13); the rest as ``ControllerLaw``'s.
    """

    def __init__(self, *, basis, fuzzy, robust, num_joints: int, sliding, gamma, budget, limit, scale=None,
                 sample_period: float, observer: Observer):
        super().__init__()
        n = num_joints
        self.controller = law_parameters(basis=basis, fuzzy=fuzzy, robust=robust, sliding=sliding, gamma=gamma,
                                         budget=budget, limit=limit, scale=scale, sample_period=sample_period)
        self.observer = observer
        self.work = workspace(self.controller.basis, n)  # the pass's scratch buffers, written within a call
        kernel_cache.load(kernel_cache.warm_call(controller_kernel.observed_pass))
        self._pass = kernel_cache.compiled(controller_kernel.observed_pass)  # as ControllerLaw's
        size = 9 * n + basis.num_rules * n + 1
        self.signals_port = self.DeclareVectorInputPort("signals", 3 * n + size)
        self.DeclareVectorOutputPort("torque_and_state", size, self._calc,
                                     prerequisites_of_calc={self.signals_port.ticket()})

    def _calc(self, context, output):
        # Into the output's own buffer (a writable view of it): no array returned, no copy.
        self._pass(output.get_mutable_value(), self.signals_port.Eval(context), self.observer, self.controller,
                   self.work)


def held_initial(num_joints: int, z0, theta0, theta_s0) -> np.ndarray:
    """The held output before the first tick (9 n + R n + 1): the state (Theta0 (R n), theta_s0 (1), z0 (2n)) where
    the law's output has it, zeros elsewhere."""
    n, theta0 = num_joints, np.asarray(theta0, dtype=float).ravel()
    return np.concatenate([np.zeros(5 * n), theta0, [float(theta_s0)], np.zeros(2 * n), np.asarray(z0, dtype=float)])
