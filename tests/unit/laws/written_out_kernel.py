"""An oracle, not the package's code: ``laws.controller_kernel.controller_pass`` as it was written out in one function
(28 positional parameters) before it was composed from its parts, kept so that the composed pass is held to it to the
last bit (test_controller_kernel.py). Its docstring as it was:

The fuzzy controller's whole evaluation as one compiled call: s and the fuzzy input from the error, the basis,
Theta's projected law, the robust term and theta_s's law, and the torque's assembly tau = K clip(b tau_d + tau_s, -S, S)
(``diagrams.controllers.fuzzy``).

``controller_pass`` computes what the unfused loop's ``sliding_gain`` and ``fuzzy_input`` compute, then what
``laws.kernels.fuzzy_pass`` and ``laws.robust_kernels.robust_pass`` compute, and then what its C++ blocks compute
(``fuzzy_budget``, ``torque_sum``, ``saturation``, ``joint_scale``), in their order:
tests/unit/laws/test_controller_kernel.py holds it to them to the last bit, and
tests/integration/test_fused_controller.py the loops.

It is written out in one function, each part the code of the kernel part it repeats (``normalised_memberships``,
``_tree_product``, ``_per_joint_rows``, ``_law_into``, ``_robust_into``), rather than calling them: with an empty
cache numba compiled it in 2.9 to 3.3 s CPU here, against 3.7 to 3.9 s with those parts inlined by numba
(``inline="always"``, whose IR copies cost the difference) and 6.3 to 6.5 s as the chain of kernels it was (one run
each, alternated, on a loaded 2-core machine; ``kernel_cache.load``'s whole compile, numba's target set-up included,
went from 5.3 to 6.8 s to 2.4 to 3.7 s). min and max are written out as numba computes them (max(a, b) is
b if b > a else a, min(a, b) b if b < a else a: the same numbers), which spares compiling their two overloads (about
0.04 s each in a fresh process). A change to one of those parts is a change here too; the tests above fail until
both agree.
"""

import math

import numpy as np
from numba import njit

from afofc_drake.laws.controller_kernel import _LOG2, _SIG_CLIP, ADDITIVE, GRID, PER_JOINT
from afofc_drake.laws.fuzzy import _TINY


@njit
def controller_pass(out, e, q, x_desired, theta, theta_s, sliding, input_of, c, inv_w, is_gauss, bounds, layout,
                    num_joints, gamma, lo, hi, delta, h, eps0, gamma_s, lo_s, hi_s, delta_s, budget, limit, scale,
                    scaled):
    """Writes (tau (n), tau_d (n), tau_s (n), x (2 n), Theta' or Theta_next (R n), theta_s' or theta_s_next (1)),
    concatenated, into ``out`` (5 n + R n + 1), every entry: ``ControllerLaw`` passes its output's own buffer, which
    spares a copy, and returning an array would box it at every call (numba unpickles its dtype each time).

    From the error ``e`` = (e1, e2) (2n), the measured ``q`` (n) and ``x_desired`` = (q_d, q_d') (2n): s = S e with
    ``sliding`` S = phi_g0 B^T P (n x 2n), summed column after column as the unfused loop's ``sliding_gain`` (a
    MatrixGain) sums it, and the fuzzy input x = (q, q_d' - e2) (its ``fuzzy_input``). Then tau_d and Theta's part
    are ``fuzzy_pass``'s (basis ``input_of`` ... ``num_joints``, law ``gamma`` ... ``h``), tau_s and theta_s's part
    ``robust_pass``'s (``theta_s`` (1), ``eps0`` ... ``delta_s``, the same s and h), and tau [N m] = K u with
    u = min(max(b tau_d + tau_s, -S), S), ``budget`` b (n), ``limit`` S (n) and ``scale`` K (n x n), applied where
    ``scaled`` (K = I otherwise), summed like S e."""
    n = q.size
    rates = theta.size
    # s = S e and x = (q, q_d' - e2), x also to the output (at 3 n); s starts at 0.0 as np.zeros would (np.empty
    # spares compiling np.zeros)
    s = np.empty(n)
    for j in range(n):
        s[j] = 0.0
    for k in range(2 * n):
        for j in range(n):
            s[j] += sliding[j, k] * e[k]
    x = np.empty(2 * n)
    for j in range(n):
        x[j] = q[j]
        x[n + j] = x_desired[n + j] - e[n + j]
        out[3 * n + j] = x[j]
        out[4 * n + j] = x[n + j]
    # normalised_memberships: mu, input by input, in the log domain where every set of an input underflows
    m = c.size
    mu = np.empty(m)
    for k in range(m):
        z = (x[input_of[k]] - c[k]) * inv_w[k]
        clipped = _SIG_CLIP if _SIG_CLIP < z else z  # noqa: FURB136 (min(z, _SIG_CLIP))
        mu[k] = math.exp(-z * z) if is_gauss[k] else 1.0 / (1.0 + math.exp(clipped))
    for i in range(bounds.size - 1):
        a, b = bounds[i], bounds[i + 1]
        total = 0.0
        for k in range(a, b):
            total += mu[k]
        if total > _TINY:
            for k in range(a, b):
                mu[k] /= total
            continue
        top = -math.inf
        for k in range(a, b):
            z = (x[input_of[k]] - c[k]) * inv_w[k]
            if is_gauss[k]:
                mu[k] = -z * z
            elif z == 0.0:
                mu[k] = -_LOG2
            elif z < 0.0:
                mu[k] = -(0.0 + math.log1p(math.exp(z)))
            elif z > 0.0:
                mu[k] = -(z + math.log1p(math.exp(-z)))
            else:
                mu[k] = z  # nan
            top = mu[k] if mu[k] > top else top  # noqa: FURB136 (max(top, mu[k]))
        total = 0.0
        for k in range(a, b):
            mu[k] = math.exp(mu[k] - top)
            total += mu[k]
        for k in range(a, b):
            mu[k] /= total
    if layout == GRID:
        # _tree_product: the full grid's xi, factors paired level by level, an odd last one carried (the factors'
        # sizes in a copy of bounds: an int64 buffer without compiling np.empty for int64 too)
        count = bounds.size - 1
        sizes = bounds.copy()
        for i in range(count):
            sizes[i] = bounds[i + 1] - bounds[i]
        xi = mu
        while count > 1:
            pairs = count // 2
            merged = (count + 1) // 2
            size = 0
            for p in range(merged):
                size += sizes[2 * p] * sizes[2 * p + 1] if p < pairs else sizes[count - 1]
            level = np.empty(size)
            src = 0
            dst = 0
            for p in range(pairs):
                na, nb = sizes[2 * p], sizes[2 * p + 1]
                for i in range(na):
                    for k in range(nb):
                        level[dst + i * nb + k] = xi[src + i] * xi[src + na + k]
                src += na + nb
                dst += na * nb
                sizes[p] = na * nb
            if count % 2:
                for i in range(sizes[count - 1]):
                    level[dst + i] = xi[src + i]
                sizes[pairs] = sizes[count - 1]
            xi, count = level, merged
    else:
        # _per_joint_rows: row j joint j's position sets times its velocity sets (divided by n: additive, shared)
        width = bounds[1] - bounds[0]
        xi = np.empty(num_joints * width * width)
        for j in range(num_joints):
            position, velocity = bounds[j], bounds[num_joints + j]
            for a in range(width):
                for b in range(width):
                    product = mu[position + a] * mu[velocity + b]
                    xi[(j * width + a) * width + b] = product / num_joints if layout == ADDITIVE else product
    # _law_into: tau_d at n, Theta' or Theta_next at 5 n
    shared = layout != PER_JOINT
    rules = xi.size if shared else xi.size // n
    for j in range(n):
        row = 0 if shared else j * rules
        gain = gamma[j] * s[j]
        total = 0.0
        for r in range(rules):
            k = j * rules + r
            t = theta[k]
            total += t * xi[row + r]
            raw = gain * xi[row + r]
            if t > hi and raw > 0.0:
                raw *= 1.0 + (hi - t) / delta
            elif t < lo and raw < 0.0:
                raw *= 1.0 + (t - lo) / delta
            if h != 0.0:
                raw, floor, ceiling = t + h * raw, lo - delta, hi + delta
                raw = floor if floor > raw else raw  # noqa: FURB136 (max(raw, floor))
                raw = ceiling if ceiling < raw else raw  # noqa: FURB136 (min(raw, ceiling))
            out[5 * n + k] = raw
        out[n + j] = total
    # _robust_into: tau_s at 2 n, theta_s' or theta_s_next last
    t_s = theta_s[0]
    drive = 0.0
    for j in range(n):
        t = math.tanh(s[j] / eps0)
        out[2 * n + j] = t_s * t
        drive += s[j] * t
    raw = gamma_s * drive
    if t_s > hi_s and raw > 0.0:
        raw *= 1.0 + (hi_s - t_s) / delta_s
    elif t_s < lo_s and raw < 0.0:
        raw *= 1.0 + (t_s - lo_s) / delta_s
    if h != 0.0:
        raw, floor, ceiling = t_s + h * raw, lo_s - delta_s, hi_s + delta_s
        raw = floor if floor > raw else raw  # noqa: FURB136
        raw = ceiling if ceiling < raw else raw  # noqa: FURB136
    out[5 * n + rates] = raw
    # the assembly: u = clip(b tau_d + tau_s, -S, S), tau = K u (or u)
    if scaled:
        for i in range(n):
            out[i] = 0.0
    for k in range(n):
        u, floor, ceiling = budget[k] * out[n + k] + out[2 * n + k], -limit[k], limit[k]
        u = floor if floor > u else u  # noqa: FURB136
        u = ceiling if ceiling < u else u  # noqa: FURB136
        if scaled:
            for i in range(n):
                out[i] += scale[i, k] * u
        else:
            out[k] = u
