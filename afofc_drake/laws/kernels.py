"""The fuzzy law's arithmetic compiled with numba: the fuzzy basis, Theta's projected law and tau_d (the robust
term's kernel is ``laws.robust_kernels``, the fused controller's ``laws.controller_kernel``; ``laws.kernel_cache``
loads them).

Each kernel computes what its numpy reference computes (``laws.fuzzy``, ``laws.adaptation``,
``laws.robust``), which stays the definition; tests/unit/laws/test_kernels.py holds the two to 1e-12 at
random inputs, far outside every set included. The kernels exist because a derivative evaluation of the
loop calls each block's law once: a dozen small numpy calls cost about 1 us each, a compiled loop over the
same few hundred numbers a fraction of that.

The unfused ``FuzzyLaw`` calls ``fuzzy_pass`` (and ``controller_kernel.controller_pass`` repeats its code, written
out); the others are the previous formulation, which tests hold it to, bit for bit. Theta is laid out as in
``AdaptiveFuzzyController``: joint j's R consequents at j R ... j R + R - 1.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from afofc_drake.laws.fuzzy import _TINY, AdditiveBasis, FuzzyBasis, PerJointBasis

_LOG2 = math.log(2.0)
_SIG_CLIP = 700.0  # exp(700) is finite: the sigmoid's exponent is clipped there, as in laws.fuzzy


@njit(cache=True, inline="always")
def normalised_memberships(x, input_of, c, inv_w, is_gauss, bounds):
    """mu_ij / sum_j mu_ij for every set of every input (concatenated in input order), as
    ``FuzzyBasis.normalised_memberships``; an input whose memberships all underflow is normalised in the
    log domain. There numba's ``np.logaddexp(0, z)`` is written out as it computes it (``npy_logaddexp``:
    0 + log1p(exp(z)) for z < 0, z + log1p(exp(-z)) for z > 0, log 2 at 0): the ufunc costs seconds of compile;
    likewise math.exp for np.exp on a float (numba lowers both to the same LLVM intrinsic, without the ufunc's
    typing)."""
    m = c.size
    mu = np.empty(m)
    for k in range(m):
        z = (x[input_of[k]] - c[k]) * inv_w[k]
        mu[k] = math.exp(-z * z) if is_gauss[k] else 1.0 / (1.0 + math.exp(min(z, _SIG_CLIP)))
    for i in range(bounds.size - 1):
        a, b = bounds[i], bounds[i + 1]
        total = 0.0
        for k in range(a, b):
            total += mu[k]
        if total > _TINY:
            for k in range(a, b):
                mu[k] /= total
            continue
        # Far outside every set of this input: log mu, shifted by its largest, then normalised.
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
            top = max(top, mu[k])
        total = 0.0
        for k in range(a, b):
            mu[k] = math.exp(mu[k] - top)
            total += mu[k]
        for k in range(a, b):
            mu[k] /= total
    return mu


@njit(cache=True)
def grid_basis(x, input_of, c, inv_w, is_gauss, bounds):
    """xi(x) over the full grid of rules, (1, R): the C-order outer product of the inputs' normalised
    memberships, formed as ``FuzzyBasis.__call__`` forms it (adjacent factors paired, level by level, an odd
    last one carried), so that the products are rounded alike."""
    mu = normalised_memberships(x, input_of, c, inv_w, is_gauss, bounds)
    factors = [mu[bounds[i]:bounds[i + 1]].copy() for i in range(bounds.size - 1)]
    while len(factors) > 1:
        paired = []
        for p in range(0, len(factors) - 1, 2):
            a, b = factors[p], factors[p + 1]
            product = np.empty(a.size * b.size)
            for i in range(a.size):
                for k in range(b.size):
                    product[i * b.size + k] = a[i] * b[k]
            paired.append(product)
        if len(factors) % 2:
            paired.append(factors[-1])
        factors = paired
    return factors[0].reshape(1, -1)


@njit(cache=True)
def per_joint_basis(x, input_of, c, inv_w, is_gauss, bounds, num_joints):
    """Xi (n, R): row j the outer product of joint j's position and velocity memberships (``PerJointBasis``),
    inputs ordered (q1 ... qn, q1' ... qn')."""
    mu = normalised_memberships(x, input_of, c, inv_w, is_gauss, bounds)
    return _per_joint_rows(mu, bounds, num_joints, False).reshape(num_joints, -1)


@njit(cache=True)
def _fuzzy_pass(theta, s, gamma, xi, lo, hi, delta, h):
    """tau_d = Theta^T xi (xi (1, R) shared by every joint, or (n, R) one row a joint) and the projected law
    Proj(Theta, Gd_j s_j xi) column by column, in one pass, concatenated (n + R n). h = 0: the rate itself;
    h > 0: the sampled step, clip(Theta + h rate, lo - delta, hi + delta)."""
    rules = xi.shape[1]
    n = s.size
    shared = xi.shape[0] == 1
    out = np.empty(n + n * rules)
    for j in range(n):
        row = 0 if shared else j
        gain = gamma[j] * s[j]
        total = 0.0
        for r in range(rules):
            k = j * rules + r
            t = theta[k]
            total += t * xi[row, r]
            raw = gain * xi[row, r]
            if t > hi and raw > 0.0:
                raw *= 1.0 + (hi - t) / delta
            elif t < lo and raw < 0.0:
                raw *= 1.0 + (t - lo) / delta
            out[n + k] = raw if h == 0.0 else min(max(t + h * raw, lo - delta), hi + delta)
        out[j] = total
    return out


@njit(cache=True)
def fuzzy_rates(theta, s, gamma, xi, lo, hi, delta):
    """(tau_d (n), Theta' (R n)) concatenated: ``fuzzy.FuzzyBasis`` products summed into Theta^T xi, and
    ``adaptation.project`` of the outer product Gd_j s_j xi, ``gamma`` (n) the per-joint gains."""
    return _fuzzy_pass(theta, s, gamma, xi, lo, hi, delta, 0.0)


@njit(cache=True)
def fuzzy_tick(theta, s, gamma, xi, lo, hi, delta, h):
    """One sampled tick, (tau_d (n), Theta_next (R n)) concatenated: tau_d at this Theta, and
    ``adaptation.projected_step`` of the projected rate."""
    return _fuzzy_pass(theta, s, gamma, xi, lo, hi, delta, h)


@njit(cache=True)
def grid_fuzzy_pass(x, input_of, c, inv_w, is_gauss, bounds, theta, s, gamma, lo, hi, delta, h):
    """``_fuzzy_pass`` at xi = ``grid_basis(x)``: the basis and the law in one call from Python."""
    return _fuzzy_pass(theta, s, gamma, grid_basis(x, input_of, c, inv_w, is_gauss, bounds), lo, hi, delta, h)


@njit(cache=True)
def per_joint_fuzzy_pass(x, input_of, c, inv_w, is_gauss, bounds, num_joints, additive, theta, s, gamma, lo, hi,
                         delta, h):
    """``_fuzzy_pass`` at xi = ``per_joint_basis(x)``, or, ``additive``, at that basis as one row shared by every
    joint over n (``AdditiveBasis``)."""
    xi = per_joint_basis(x, input_of, c, inv_w, is_gauss, bounds, num_joints)
    if additive:
        xi = xi.reshape(1, -1) / num_joints
    return _fuzzy_pass(theta, s, gamma, xi, lo, hi, delta, h)


# The kernels the systems call, and what they are made of. numba's compile time (with an empty cache) goes to each
# njit function's own module, CPython wrapper and LLVM passes (a caller's module links and optimises its callees'
# again), to each construct's generated code (an array's allocation, a reshape, a 2-D index, a ufunc's typing) and
# grows fast with lists and tuples between kernels (a robust pass through a tuple-returning kernel took 8 to 11 s):
# so the hot path is written in flat buffers, its parts write into the caller's output at given offsets and are
# inlined (``inline="always"``) into ``fuzzy_pass`` and ``robust_kernels.robust_pass``, and ``controller_kernel``
# writes the same code out in one function. They compute what the previous formulation above computes, operation
# for operation (tests/unit/laws/test_kernels.py holds them equal to the last bit).

GRID, PER_JOINT, ADDITIVE = 0, 1, 2  # ``fuzzy_pass``'s layouts of xi


@njit(inline="always")
def _tree_product(mu, bounds):
    """The full grid's xi (R,) from the inputs' normalised memberships, the outer products paired level by level
    as ``grid_basis`` pairs them (an odd last factor carried), in flat buffers."""
    count = bounds.size - 1
    sizes = np.empty(count, np.int64)
    for i in range(count):
        sizes[i] = bounds[i + 1] - bounds[i]
    buf = mu  # not written: each level writes a new buffer
    while count > 1:
        pairs = count // 2
        merged = (count + 1) // 2
        total = 0
        for p in range(merged):
            total += sizes[2 * p] * sizes[2 * p + 1] if p < pairs else sizes[count - 1]
        new_buf = np.empty(total)
        src = 0
        dst = 0
        for p in range(pairs):
            na, nb = sizes[2 * p], sizes[2 * p + 1]
            for i in range(na):
                for k in range(nb):
                    new_buf[dst + i * nb + k] = buf[src + i] * buf[src + na + k]
            src += na + nb
            dst += na * nb
            sizes[p] = na * nb  # pair p's product is factor p of the next level (read: 2 p, 2 p + 1 >= p)
        if count % 2:
            for i in range(sizes[count - 1]):
                new_buf[dst + i] = buf[src + i]
            sizes[pairs] = sizes[count - 1]
        buf, count = new_buf, merged
    return buf


@njit(inline="always")
def _per_joint_rows(mu, bounds, num_joints, shared):
    """Xi flat (n R): row j (at j R) the outer product of joint j's position sets (``bounds[j]``) and velocity sets
    (``bounds[n + j]``), equally many each; ``shared``: each divided by n, one row for every joint (the additive
    basis)."""
    width = bounds[1] - bounds[0]
    xi = np.empty(num_joints * width * width)
    for j in range(num_joints):
        position, velocity = bounds[j], bounds[num_joints + j]
        for a in range(width):
            for b in range(width):
                product = mu[position + a] * mu[velocity + b]
                xi[(j * width + a) * width + b] = product / num_joints if shared else product
    return xi


@njit(inline="always")
def _law_into(out, tau_at, rates_at, theta, s, gamma, xi, shared, lo, hi, delta, h):
    """``_fuzzy_pass`` on a flat xi (one row of R shared, or n rows), into ``out``: tau_d (n) at ``tau_at``, Theta'
    (h = 0) or Theta_next (h > 0) (R n) at ``rates_at``."""
    n = s.size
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
                raw = min(max(t + h * raw, lo - delta), hi + delta)
            out[rates_at + k] = raw
        out[tau_at + j] = total


@njit(cache=True)
def basis_rows(x, input_of, c, inv_w, is_gauss, bounds, layout, num_joints):
    """xi as ``fuzzy_pass`` uses it: (1, R) for the full grid (``GRID``) and the additive basis (``ADDITIVE``), shared
    by every joint; (n, R) per joint (``PER_JOINT``)."""
    mu = normalised_memberships(x, input_of, c, inv_w, is_gauss, bounds)
    if layout == GRID:
        return _tree_product(mu, bounds).reshape(1, -1)
    return _per_joint_rows(mu, bounds, num_joints, layout == ADDITIVE).reshape(num_joints if layout == PER_JOINT else 1,
                                                                             -1)


@njit(cache=True)
def fuzzy_pass(x, input_of, c, inv_w, is_gauss, bounds, layout, num_joints, theta, s, gamma, lo, hi, delta, h):
    """(tau_d (n), Theta' (h = 0) or Theta_next (h > 0) (R n)) at xi = ``basis_rows(x)``: the basis and the law in one
    call from Python, for every layout (one signature whatever the arm or the rule base)."""
    mu = normalised_memberships(x, input_of, c, inv_w, is_gauss, bounds)
    if layout == GRID:
        xi = _tree_product(mu, bounds)
    else:
        xi = _per_joint_rows(mu, bounds, num_joints, layout == ADDITIVE)
    out = np.empty(s.size + theta.size)
    _law_into(out, 0, s.size, theta, s, gamma, xi, layout != PER_JOINT, lo, hi, delta, h)
    return out


class CompiledBasis:
    """A ``FuzzyBasis``, ``PerJointBasis`` or ``AdditiveBasis`` evaluated by the kernels: ``__call__(x)`` gives xi
    as (1, R) for a full grid or the additive basis (shared by every joint), (n, R) per joint, the same numbers
    as the numpy basis (to rounding). The systems that call it load its kernel first (``kernel_cache.load``)."""

    def __init__(self, basis: FuzzyBasis | PerJointBasis | AdditiveBasis):
        grid = basis if isinstance(basis, FuzzyBasis) else basis._grid
        self.basis, self.num_rules, self.num_inputs = basis, basis.num_rules, basis.num_inputs
        self.per_joint = isinstance(basis, PerJointBasis)
        self.additive = isinstance(basis, AdditiveBasis)
        self.num_joints = basis.n if self.per_joint or self.additive else 0
        self.layout = PER_JOINT if self.per_joint else ADDITIVE if self.additive else GRID
        self._args = (grid._input_of.astype(np.int64), grid._c.astype(float), grid._inv_w.astype(float),
                      grid._is_gauss.astype(np.bool_), np.asarray(grid._bounds, dtype=np.int64), self.layout,
                      self.num_joints)

    @property
    def arguments(self) -> tuple:
        """The basis as the kernels take it: (input_of, c, inv_w, is_gauss, bounds, layout, num_joints)."""
        return self._args

    def __call__(self, x) -> np.ndarray:
        return basis_rows(np.asarray(x, dtype=float), *self._args)

    def law(self, x, theta, s, gamma, lo: float, hi: float, delta: float, h: float) -> np.ndarray:
        """(tau_d (n), Theta' (R n)) at h = 0, (tau_d, Theta_next) at a tick of h > 0 [s], as ``fuzzy_rates`` and
        ``fuzzy_tick`` at xi = ``self(x)``: basis and law in one compiled call (a tick of the loop makes one)."""
        return fuzzy_pass(x, *self._args, theta, s, gamma, lo, hi, delta, h)
