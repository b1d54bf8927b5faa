"""The fuzzy controller's whole evaluation as one compiled call: s and the fuzzy input from the error, the basis,
Theta's projected law, the robust term and theta_s's law, and the torque's assembly tau = K clip(b tau_d + tau_s, -S, S)
(``diagrams.controllers.fuzzy``).

``controller_pass`` computes what the unfused loop's ``sliding_gain`` and ``fuzzy_input`` compute, then what
``laws.kernels.fuzzy_pass`` and ``laws.robust_kernels.robust_pass`` compute, by calling them, and then what its C++
blocks compute (``fuzzy_budget``, ``torque_sum``, ``saturation``, ``joint_scale``), in their order:
tests/unit/laws/test_controller_kernel.py holds it to them to the last bit, and tests/integration/test_fused_controller.py
the loops."""

import numpy as np
from numba import njit

from afofc_drake.laws.kernels import GRID, _basis_rows, _fuzzy_pass
from afofc_drake.laws.robust_kernels import robust_pass


@njit(cache=True)
def controller_pass(e, q, x_desired, theta, theta_s, sliding, input_of, c, inv_w, is_gauss, bounds, layout, num_joints,
                    gamma, lo, hi, delta, h, eps0, gamma_s, lo_s, hi_s, delta_s, budget, limit, scale, scaled):
    """(tau (n), tau_d (n), tau_s (n), x (2 n), Theta' or Theta_next (R n), theta_s' or theta_s_next (1)) concatenated.

    From the error ``e`` = (e1, e2) (2n), the measured ``q`` (n) and ``x_desired`` = (q_d, q_d') (2n): s = S e with
    ``sliding`` S = phi_g0 B^T P (n x 2n), summed column after column as the unfused loop's ``sliding_gain`` (a
    MatrixGain) sums it, and the fuzzy input x = (q, q_d' - e2) (its ``fuzzy_input``). Then tau_d and Theta's part
    are ``fuzzy_pass`` (basis ``input_of`` ... ``num_joints``, law ``gamma`` ... ``h``), tau_s and theta_s's part
    ``robust_pass`` (``theta_s`` (1), ``eps0`` ... ``delta_s``, the same s and h), and tau [N m] = K u with
    u = min(max(b tau_d + tau_s, -S), S), ``budget`` b (n), ``limit`` S (n) and ``scale`` K (n x n), applied where
    ``scaled`` (K = I otherwise), summed like S e."""
    n = q.size
    s = np.zeros(n)
    for k in range(2 * n):
        for j in range(n):
            s[j] += sliding[j, k] * e[k]
    x = np.empty(2 * n)
    for j in range(n):
        x[j] = q[j]
        x[n + j] = x_desired[n + j] - e[n + j]
    fuzzy = _fuzzy_pass(theta, s, gamma, _basis_rows(x, input_of, c, inv_w, is_gauss, bounds, layout, num_joints),
                        lo, hi, delta, h)
    robust = robust_pass(theta_s[0], s, eps0, gamma_s, lo_s, hi_s, delta_s, h)
    rates = fuzzy.size - n
    out = np.empty(5 * n + rates + 1)
    u = np.empty(n)
    for j in range(n):
        u[j] = min(max(budget[j] * fuzzy[j] + robust[j], -limit[j]), limit[j])
        out[n + j] = fuzzy[j]
        out[2 * n + j] = robust[j]
        out[3 * n + j] = x[j]
        out[4 * n + j] = x[n + j]
    if scaled:
        for i in range(n):
            out[i] = 0.0
        for k in range(n):
            for i in range(n):
                out[i] += scale[i, k] * u[k]
    else:
        for i in range(n):
            out[i] = u[i]
    for k in range(rates):
        out[5 * n + k] = fuzzy[n + k]
    out[5 * n + rates] = robust[n]
    return out


def warm_call() -> tuple:
    """(``controller_pass``, arguments of the types ``ControllerLaw`` passes): what ``laws.kernel_cache.load`` calls to
    load it from numba's cache (or compile it) before a loop's first evaluation."""
    f, two, i = np.zeros(1), np.zeros(2), np.zeros(1, dtype=np.int64)
    basis = (i, f, f, np.zeros(1, dtype=np.bool_), np.array([0, 1], dtype=np.int64), GRID, 0)
    return controller_pass, (two, f, two, f, f, np.zeros((1, 2)), *basis, f, -1.0, 1.0, 0.1, 0.0, 1.0, 1.0, -1.0, 1.0,
                             0.1, f, f, np.zeros((1, 1)), False)
