"""The robust term's arithmetic compiled with numba (``laws.kernels`` loads it with the fuzzy law's kernels).

``robust_term`` computes what ``laws.robust.robust_torque`` and ``laws.adaptation.project_scalar`` compute
(tests/unit/laws/test_kernels.py holds them to 1e-12); ``robust_rates`` and ``robust_tick`` are its continuous
and sampled forms, and ``robust_pass``, the one the systems call, computes both in one flat loop, operation for
operation (held to them to the last bit).
"""

import numpy as np
from numba import njit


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


# The kernel the systems call: flat (no tuple between kernels), because numba's compile time grows fast with those
# (a robust pass through ``robust_term``'s tuple took 8 to 11 s to compile with an empty cache, the flat one under 1 s).


@njit(cache=True)
def robust_pass(theta_s, s, eps0, gamma, lo, hi, delta, h):
    """(tau_s (n), then theta_s' (h = 0) or the sampled step clip(theta_s + h theta_s', lo - delta, hi + delta)), as
    ``robust_rates`` and ``robust_tick``, in one flat loop."""
    n = s.size
    out = np.empty(n + 1)
    drive = 0.0
    for j in range(n):
        t = np.tanh(s[j] / eps0)
        out[j] = theta_s * t
        drive += s[j] * t
    raw = gamma * drive
    if theta_s > hi and raw > 0.0:
        raw *= 1.0 + (hi - theta_s) / delta
    elif theta_s < lo and raw < 0.0:
        raw *= 1.0 + (theta_s - lo) / delta
    out[n] = raw if h == 0.0 else min(max(theta_s + h * raw, lo - delta), hi + delta)
    return out


ROBUST_KERNELS = (robust_term, robust_rates, robust_tick)  # the previous formulation, which tests hold robust_pass to
