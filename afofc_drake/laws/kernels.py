"""The controller's arithmetic compiled with numba: the fuzzy basis, Theta's projected law, tau_d and the robust term.

Each kernel computes what its numpy reference computes (``laws.fuzzy``, ``laws.adaptation``,
``laws.robust``), which stays the definition; tests/unit/laws/test_kernels.py holds the two to 1e-12 at
random inputs, far outside every set included. The kernels exist because a derivative evaluation of the
loop calls each block's law once: a dozen small numpy calls cost about 1 us each, a compiled loop over the
same few hundred numbers a fraction of that.

Compiled on first call and cached on disk (``cache=True``, next to this file or in ``NUMBA_CACHE_DIR``),
so a fresh process, a Dask worker included, loads them instead of compiling. Every caller passes the
same types (float64 arrays, float scalars), so each kernel has one signature: one compilation a process
at most. Theta is laid out as in ``AdaptiveFuzzyController``: joint j's R consequents at j R ... j R + R - 1.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from afofc_drake.laws.fuzzy import _TINY, AdditiveBasis, FuzzyBasis, PerJointBasis

_SIG_CLIP = 700.0  # exp(700) is finite: the sigmoid's exponent is clipped there, as in laws.fuzzy


@njit(cache=True)
def normalised_memberships(x, input_of, c, inv_w, is_gauss, bounds):
    """mu_ij / sum_j mu_ij for every set of every input (concatenated in input order), as
    ``FuzzyBasis.normalised_memberships``; an input whose memberships all underflow is normalised in the
    log domain."""
    m = c.size
    mu = np.empty(m)
    for k in range(m):
        z = (x[input_of[k]] - c[k]) * inv_w[k]
        mu[k] = np.exp(-z * z) if is_gauss[k] else 1.0 / (1.0 + np.exp(min(z, _SIG_CLIP)))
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
        top = -np.inf
        for k in range(a, b):
            z = (x[input_of[k]] - c[k]) * inv_w[k]
            mu[k] = -z * z if is_gauss[k] else -np.logaddexp(0.0, z)
            top = max(top, mu[k])
        total = 0.0
        for k in range(a, b):
            mu[k] = np.exp(mu[k] - top)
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
    width = bounds[1] - bounds[0]
    xi = np.empty((num_joints, width * width))
    for j in range(num_joints):
        position, velocity = bounds[j], bounds[num_joints + j]
        for a in range(width):
            for b in range(width):
                xi[j, a * width + b] = mu[position + a] * mu[velocity + b]
    return xi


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


@njit(cache=True)
def robust_term(theta_s, s, eps0, gamma, lo, hi, delta):
    """(tau_s = theta_s tanh(s / eps0) (n), theta_s' = Proj(theta_s, Gs s^T tanh(s / eps0))), as
    ``robust.robust_torque`` and ``adaptation.project_scalar``."""
    tau = np.empty(s.size)
    drive = 0.0
    for j in range(s.size):
        t = np.tanh(s[j] / eps0)
        tau[j] = theta_s * t
        drive += s[j] * t
    raw = gamma * drive
    if theta_s > hi and raw > 0.0:
        raw *= 1.0 + (hi - theta_s) / delta
    elif theta_s < lo and raw < 0.0:
        raw *= 1.0 + (theta_s - lo) / delta
    return tau, raw


@njit(cache=True)
def _robust_pass(theta_s, s, eps0, gamma, lo, hi, delta, h):
    """(tau_s (n), then theta_s' (h = 0) or the sampled step clip(theta_s + h theta_s', lo - delta, hi + delta))."""
    tau, rate = robust_term(theta_s, s, eps0, gamma, lo, hi, delta)
    out = np.empty(s.size + 1)
    out[:s.size] = tau
    out[s.size] = rate if h == 0.0 else min(max(theta_s + h * rate, lo - delta), hi + delta)
    return out


@njit(cache=True)
def robust_rates(theta_s, s, eps0, gamma, lo, hi, delta):
    """(tau_s (n), theta_s') concatenated: ``robust_term`` as one vector."""
    return _robust_pass(theta_s, s, eps0, gamma, lo, hi, delta, 0.0)


@njit(cache=True)
def robust_tick(theta_s, s, eps0, gamma, lo, hi, delta, h):
    """One sampled tick of the robust term, (tau_s (n), theta_s_next) concatenated: ``robust_term``, and
    ``adaptation.projected_step_scalar`` of its rate."""
    return _robust_pass(theta_s, s, eps0, gamma, lo, hi, delta, h)


class CompiledBasis:
    """A ``FuzzyBasis``, ``PerJointBasis`` or ``AdditiveBasis`` evaluated by the kernels: ``__call__(x)`` gives xi
    as (1, R) for a full grid or the additive basis (shared by every joint), (n, R) per joint, the same numbers
    as the numpy basis (to rounding)."""

    def __init__(self, basis: FuzzyBasis | PerJointBasis | AdditiveBasis):
        grid = basis if isinstance(basis, FuzzyBasis) else basis._grid
        self.basis, self.num_rules, self.num_inputs = basis, basis.num_rules, basis.num_inputs
        self.per_joint = isinstance(basis, PerJointBasis)
        self.additive = isinstance(basis, AdditiveBasis)
        self.num_joints = basis.n if self.per_joint or self.additive else 0
        self._args = (grid._input_of.astype(np.int64), grid._c.astype(float), grid._inv_w.astype(float),
                      grid._is_gauss.astype(np.bool_), np.asarray(grid._bounds, dtype=np.int64))

    def __call__(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if self.per_joint:
            return per_joint_basis(x, *self._args, self.num_joints)
        if self.additive:
            return per_joint_basis(x, *self._args, self.num_joints).reshape(1, -1) / self.num_joints
        return grid_basis(x, *self._args)

    def law(self, x, theta, s, gamma, lo: float, hi: float, delta: float, h: float) -> np.ndarray:
        """(tau_d (n), Theta' (R n)) at h = 0, (tau_d, Theta_next) at a tick of h > 0 [s], as ``fuzzy_rates`` and
        ``fuzzy_tick`` at xi = ``self(x)``: basis and law in one compiled call (a tick of the loop makes one)."""
        if self.per_joint or self.additive:
            return per_joint_fuzzy_pass(x, *self._args, self.num_joints, self.additive, theta, s, gamma, lo, hi, delta,
                                        h)
        return grid_fuzzy_pass(x, *self._args, theta, s, gamma, lo, hi, delta, h)


KERNELS = (normalised_memberships, grid_basis, per_joint_basis, fuzzy_rates, fuzzy_tick, grid_fuzzy_pass,
           per_joint_fuzzy_pass, robust_term, robust_rates, robust_tick)
