"""The fuzzy controller's whole evaluation as one compiled call: the basis, Theta's projected law, the robust term and
theta_s's law, and the torque's assembly tau = K clip(b tau_d + tau_s, -S, S) (``diagrams.controllers.fuzzy``).

``controller_pass`` computes what ``laws.kernels.fuzzy_pass`` and ``laws.robust_kernels.robust_pass`` compute, with
their parts inlined (one compiled function, which numba compiles several times faster than a chain of kernels), and
then what the unfused loop's C++ blocks compute (``fuzzy_budget``, ``torque_sum``, ``saturation``,
``joint_scale``), in their order: tests/unit/laws/test_controller_kernel.py holds it to them to the last bit, and
tests/integration/test_fused_controller.py the loops."""

import numpy as np
from numba import njit

from afofc_drake.laws.kernels import (
    ADDITIVE,
    GRID,
    PER_JOINT,
    _law_into,
    _per_joint_rows,
    _tree_product,
    normalised_memberships,
)
from afofc_drake.laws.robust_kernels import _robust_into


@njit(cache=True)
def controller_pass(x, input_of, c, inv_w, is_gauss, bounds, layout, num_joints, theta, s, gamma, lo, hi, delta, h,
                    theta_s, eps0, gamma_s, lo_s, hi_s, delta_s, budget, limit, scale, scaled):
    """(tau (n), tau_d (n), tau_s (n), Theta' or Theta_next (R n), theta_s' or theta_s_next (1)) concatenated.

    tau_d and Theta's part are ``fuzzy_pass``'s (basis ``input_of`` ... ``num_joints``, law ``theta`` ... ``h``),
    tau_s and theta_s's part ``robust_pass``'s (``theta_s`` (1), ``eps0`` ... ``delta_s``, the same s and h), both
    written in place (their code is inlined here: one compiled function), and tau [N m] = K u with
    u = min(max(b tau_d + tau_s, -S), S), ``budget`` b (n), ``limit`` S (n) and ``scale`` K (n x n), applied where
    ``scaled`` (K = I otherwise); K u is summed column after column, as a MatrixGain sums it."""
    n = s.size
    rates = theta.size
    out = np.empty(3 * n + rates + 1)
    mu = normalised_memberships(x, input_of, c, inv_w, is_gauss, bounds)
    if layout == GRID:
        xi = _tree_product(mu, bounds)
    else:
        xi = _per_joint_rows(mu, bounds, num_joints, layout == ADDITIVE)
    _law_into(out, n, 3 * n, theta, s, gamma, xi, layout != PER_JOINT, lo, hi, delta, h)
    _robust_into(out, 2 * n, 3 * n + rates, theta_s[0], s, eps0, gamma_s, lo_s, hi_s, delta_s, h)
    if scaled:
        for i in range(n):
            out[i] = 0.0
    for k in range(n):
        v = budget[k] * out[n + k] + out[2 * n + k]
        v = max(v, -limit[k])
        v = min(v, limit[k])
        if scaled:
            for i in range(n):
                out[i] += scale[i, k] * v
        else:
            out[k] = v
    return out


def warm_call() -> tuple:
    """(``controller_pass``, arguments of the types ``ControllerLaw`` passes): what ``laws.kernel_cache.load`` calls to load it
    from numba's cache (or compile it) before a loop's first evaluation."""
    x, f, i = np.zeros(2), np.zeros(1), np.zeros(1, dtype=np.int64)
    basis = (i, f, f, np.zeros(1, dtype=np.bool_), np.array([0, 1], dtype=np.int64), GRID, 0)
    return controller_pass, (x[:1], *basis, f, f, f, -1.0, 1.0, 0.1, 0.0, f, 1.0, 1.0, -1.0, 1.0, 0.1, f, f,
                             np.zeros((1, 1)), False)
