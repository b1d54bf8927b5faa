"""The fuzzy controller's arithmetic, compiled with numba: the one implementation of each part, which the fused pass
(``controller_pass``, ``systems.controller_law``), its sampled output-feedback form (``observed_pass``, the observer's
step first: ``systems.observed_controller_law``) and the unfused blocks (``fuzzy_pass`` for ``systems.fuzzy_law``,
``robust_pass`` for ``systems.robust_law``) call alike.

Parts, in a tick's order (eqs. 3, 6, 8, 13, 16, 17):
- ``linear_step_into`` (the sampled output-feedback form only): the high-gain observer's step (eq. 13),
  e_hat = C z + D e1 and z_next = A z + B e1 (``Observer``), which ``observed_pass`` takes first;
- ``controller_into``: s = S e, S = phi_g0 B^T P (n x 2n), summed column after column as Drake's MatrixGain sums it,
  and the fuzzy input x = (q, q_d' - e2), then the parts below;
- ``memberships`` and ``rule_products``: xi(x) of the full grid, the per-joint or the additive rule base (``Basis``);
- ``law_into``: tau_d = Theta^T xi and Theta's projected law (``Law``), ``robust_into``: tau_s = theta_s tanh(s / eps0)
  and theta_s's (``Robust``), both through ``projected``, the one projection (and sampled step) of a parameter;
- ``assemble_into``: tau = K clip(b tau_d + tau_s, -S, S) (``Assembly``).

The parameters are the typed records of ``laws.kernel_records`` (``typing.NamedTuple``, which numba passes as
tuples), built there; a pass reads them by field name alone. The parts are held to the numpy definition
(``laws.fuzzy``, ``laws.adaptation``, ``laws.robust``) to 1e-12 (tests/unit/laws/test_kernels.py), and the composed
pass to the kernel it was written out as before (tests/unit/laws/written_out_kernel.py, the oracle) to the last bit
(test_controller_kernel.py).

Every part lives in this one file because numba's cache on disk is keyed by the source file of the cached function
alone: a change to a callee in another file would leave a stale ``controller_pass`` in the cache. The parts are
compiled once each (no ``inline``: numba's IR inlining copies cost compile time) and LLVM inlines them when it links
the caller. min and max are written out as numba computes them (max(a, b) is b if b > a else a, min(a, b) b if b < a
else a: the same numbers), which spares compiling their overloads; math.exp, math.log1p and math.tanh stand for
their numpy ufuncs on a float (numba lowers both to the same code, without the ufunc's typing).
"""

import math

from numba import njit

from afofc_drake.laws.fuzzy import _TINY

GRID, PER_JOINT, ADDITIVE = 0, 1, 2  # the layouts of xi: one row shared (grid, additive), one row a joint
_LOG2 = math.log(2.0)
_SIG_CLIP = 700.0  # exp(700) is finite: the sigmoid's exponent is clipped there
# The passes the systems call, cached on disk; the parts, compiled into them (no CPython or C wrapper of their own:
# numba spends about 0.07 s on each). error_model="numpy": no division-by-zero checks (ZeroDivisionError) in the
# generated code, which shortens its compile; no divisor here can be zero (delta, eps0 > 0 by validation, every
# membership sum > 1e-250 or >= 1), and the numbers are the same.
_top = njit(cache=True, error_model="numpy")
_part = njit(no_cpython_wrapper=True, no_cfunc_wrapper=True, error_model="numpy")


@_part
def projected(t, raw, lo, hi, delta, h):
    """The paper's projection of the rate ``raw`` at the parameter ``t``: an outward rate beyond hi scaled by
    1 + (hi - t) / delta (zero on the outer edge), likewise below lo. h = 0: that rate; h > 0 [s]: the sampled step
    clip(t + h rate, lo - delta, hi + delta), which keeps the bound at every tick."""
    if t > hi and raw > 0.0:
        raw *= 1.0 + (hi - t) / delta
    elif t < lo and raw < 0.0:
        raw *= 1.0 + (t - lo) / delta
    if h != 0.0:
        raw, floor, ceiling = t + h * raw, lo - delta, hi + delta
        raw = floor if floor > raw else raw  # noqa: FURB136 (max(raw, floor))
        raw = ceiling if ceiling < raw else raw  # noqa: FURB136 (min(raw, ceiling))
    return raw


@_part
def memberships(mu, x, at, basis):
    """Into ``mu`` (m): mu_ij / sum_j mu_ij for every set of every input (concatenated in input order), x read at
    ``at``. An input whose memberships all underflow (far outside every set) is normalised in the log domain: log mu
    shifted by its largest, numba's np.logaddexp(0, z) written out as it computes it (0 + log1p(exp(z)) for z < 0,
    z + log1p(exp(-z)) for z > 0, log 2 at 0)."""
    c, inv_w, bounds, gauss = basis.c, basis.inv_w, basis.bounds, basis.is_gauss
    for k in range(c.size):
        z = (x[at + basis.input_of[k]] - c[k]) * inv_w[k]
        clipped = _SIG_CLIP if _SIG_CLIP < z else z  # noqa: FURB136 (min(z, _SIG_CLIP))
        mu[k] = math.exp(-z * z) if gauss[k] else 1.0 / (1.0 + math.exp(clipped))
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
            z = (x[at + basis.input_of[k]] - c[k]) * inv_w[k]
            if gauss[k]:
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


@_part
def rule_products(work, basis):
    """Into ``work.xi`` from ``work.mu``: the full grid's xi (R) in the C order of the outer product, factors paired
    level by level, an odd last one carried, the levels alternating between ``work.xi`` and ``work.spare`` so that
    the last lands in xi (``GRID``); or n rows of R, row j joint j's position sets (``bounds[j]``) times its velocity
    sets (``bounds[n + j]``), each over n where ``ADDITIVE`` (one xi shared, the rows side by side)."""
    bounds, mu, sizes = basis.bounds, work.mu, work.sizes
    count = bounds.size - 1
    if basis.layout != GRID:
        n = basis.num_joints
        width = bounds[1] - bounds[0]
        for j in range(n):
            for a in range(width):
                for b in range(width):
                    product = mu[bounds[j] + a] * mu[bounds[n + j] + b]
                    work.xi[(j * width + a) * width + b] = product / n if basis.layout == ADDITIVE else product
        return
    levels = 0
    for i in range(count):
        sizes[i] = bounds[i + 1] - bounds[i]
        levels += 1 if (1 << levels) < count else 0
    if levels == 0:
        for i in range(sizes[0]):
            work.xi[i] = mu[i]
    into_xi = levels % 2 == 1
    src = mu
    while count > 1:
        dst = work.xi if into_xi else work.spare
        pairs = count // 2
        read = write = 0
        for p in range(pairs):
            na, nb = sizes[2 * p], sizes[2 * p + 1]
            for i in range(na):
                for k in range(nb):
                    dst[write + i * nb + k] = src[read + i] * src[read + na + k]
            read += na + nb
            write += na * nb
            sizes[p] = na * nb  # pair p's product is factor p of the next level (read: 2 p, 2 p + 1 >= p)
        if count % 2:
            for i in range(sizes[count - 1]):
                dst[write + i] = src[read + i]
            sizes[pairs] = sizes[count - 1]
        src, into_xi, count = dst, not into_xi, (count + 1) // 2


@_part
def law_into(out, tau_at, rates_at, theta, s, xi, law, shared):
    """Into ``out``: tau_d = Theta^T xi (n) at ``tau_at`` and Theta' (``law.h`` = 0) or Theta_next (R n) at
    ``rates_at``, Theta column by column (joint j's R consequents at j R); xi one row shared (``shared``) or a row a
    joint."""
    n = s.size
    rules = theta.size // n
    for j in range(n):
        row = 0 if shared else j * rules
        gain = law.gamma[j] * s[j]
        total = 0.0
        for r in range(rules):
            k = j * rules + r
            t = theta[k]
            total += t * xi[row + r]
            out[rates_at + k] = projected(t, gain * xi[row + r], law.lo, law.hi, law.delta, law.h)
        out[tau_at + j] = total


@_part
def robust_into(out, tau_at, rate_at, theta_s, s, robust):
    """Into ``out``: tau_s = theta_s tanh(s / eps0) (n) at ``tau_at``, theta_s' = Proj(theta_s, Gs s^T tanh(s / eps0))
    (``robust.h`` = 0) or theta_s_next at ``rate_at``."""
    drive = 0.0
    for j in range(s.size):
        t = math.tanh(s[j] / robust.eps0)
        out[tau_at + j] = theta_s * t
        drive += s[j] * t
    out[rate_at] = projected(theta_s, robust.gamma * drive, robust.lo, robust.hi, robust.delta, robust.h)


@_top
def fuzzy_pass(out, x, theta, s, basis, law, work):
    """Into ``out``: (tau_d (n), Theta' or Theta_next (R n)) at xi(x): ``systems.fuzzy_law``'s call."""
    memberships(work.mu, x, 0, basis)
    rule_products(work, basis)
    law_into(out, 0, s.size, theta, s, work.xi, law, basis.layout != PER_JOINT)


@_top
def robust_pass(out, theta_s, s, robust):
    """Into ``out``: (tau_s (n), theta_s' or theta_s_next (1)): ``systems.robust_law``'s call."""
    robust_into(out, 0, s.size, theta_s, s, robust)


@_part
def assemble_into(out, tau_d_at, tau_s_at, assembly):
    """tau = K u (n) at 0, u = min(max(b tau_d + tau_s, -S), S) from tau_d at ``tau_d_at`` and tau_s at ``tau_s_at``
    (K u summed column after column as Drake's MatrixGain sums it; u itself where K = I)."""
    n = assembly.budget.size
    if assembly.scaled:
        for i in range(n):
            out[i] = 0.0
    for k in range(n):
        u = assembly.budget[k] * out[tau_d_at + k] + out[tau_s_at + k]
        floor, ceiling = -assembly.limit[k], assembly.limit[k]
        u = floor if floor > u else u  # noqa: FURB136
        u = ceiling if ceiling < u else u  # noqa: FURB136
        if assembly.scaled:
            for i in range(n):
                out[i] += assembly.scale[i, k] * u
        else:
            out[k] = u


@_part
def controller_into(out, e, q, x_desired, theta, theta_s, controller, work):
    """Writes (tau (n), tau_d (n), tau_s (n), x (2 n), Theta' or Theta_next (R n), theta_s' or theta_s_next (1)),
    concatenated, into ``out`` (5 n + R n + 1), every entry, from the error ``e`` = (e1, e2) (2n), the measured ``q``
    (n), ``x_desired`` = (q_d, q_d') (2n), Theta (R n) and theta_s (1): ``ControllerLaw`` passes its output's own
    buffer, which spares a copy (and returning an array would box it at every call). s = S e (S = phi_g0 B^T P) is
    summed column after column as Drake's MatrixGain sums it, and the fuzzy input is x = (q, q_d' - e2)."""
    n, sliding, s = q.size, controller.assembly.sliding, work.s
    for j in range(n):
        s[j] = 0.0
        out[3 * n + j] = q[j]
        out[4 * n + j] = x_desired[n + j] - e[n + j]
    for k in range(2 * n):
        for j in range(n):
            s[j] += sliding[j, k] * e[k]
    memberships(work.mu, out, 3 * n, controller.basis)
    rule_products(work, controller.basis)
    law_into(out, n, 5 * n, theta, s, work.xi, controller.law, controller.basis.layout != PER_JOINT)
    robust_into(out, 2 * n, 5 * n + theta.size, theta_s[0], s, controller.robust)
    assemble_into(out, n, 2 * n, controller.assembly)


@_top
def controller_pass(out, e, q, x_desired, theta, theta_s, controller, work):
    """``controller_into``: ``ControllerLaw``'s call."""
    controller_into(out, e, q, x_desired, theta, theta_s, controller, work)


@_part
def linear_step_into(out, at, M, z, z_at, N, q, x_desired):
    """Into ``out`` at ``at`` (2n): M z + N e1, z read at ``z_at``, e1 = q_d - q (as Drake's MatrixGain [I 0 -I] gives
    it); each product summed column after column from zero, then the two added, as Drake's LinearSystem forms
    C x + D u and A x + B u: the same numbers to the last bit."""
    rows, n = M.shape[0], q.size
    for i in range(rows):
        total = 0.0
        for k in range(rows):
            total += M[i, k] * z[z_at + k]
        drive = 0.0
        for k in range(n):
            drive += N[i, k] * (x_desired[k] - q[k])
        out[at + i] = total + drive


@_top
def observed_pass(out, signals, observer, controller, work):
    """``ObservedControllerLaw``'s whole tick, one call: from ``signals`` = (q (n) [rad] measured, x_desired (2n),
    held (m + 4 n): the last tick's ``out``), into ``out`` (m + 4 n, m = 5 n + R n + 1, every entry) the observer's
    step at m, e_hat = C z + D e1 (2n) and z_next = A z + B e1 (2n) at m + 2 n, z read at m + 2 n of held, then
    ``controller_into`` at 0 reading that e_hat and the held Theta (at 5 n) and theta_s (at m - 1)."""
    n = observer.B.shape[1]
    q, x_desired, held = signals[:n], signals[n:3 * n], signals[3 * n:]
    m = out.size - 4 * n
    linear_step_into(out, m, observer.C, held, m + 2 * n, observer.D, q, x_desired)
    linear_step_into(out, m + 2 * n, observer.A, held, m + 2 * n, observer.B, q, x_desired)
    controller_into(out, out[m:], q, x_desired, held[5 * n:m - 1], held[m - 1:m], controller, work)
