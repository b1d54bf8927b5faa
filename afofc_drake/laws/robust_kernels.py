"""The robust term's arithmetic compiled with numba (``laws.kernel_cache`` loads it where a block calls it).

``robust_pass``, the kernel the unfused ``RobustLaw`` calls, computes what ``laws.robust.robust_torque`` and
``laws.adaptation.project_scalar`` / ``projected_step_scalar`` compute (tests/unit/laws/test_kernels.py holds it to
them to 1e-12), in one flat loop (``_robust_into``, which ``controller_kernel.controller_pass`` writes out too):
numba's compile time grows fast with tuples between kernels (a pass through a tuple-returning robust kernel took 8 to
11 s to compile with an empty cache, the flat one under 1 s).
"""

import math

import numpy as np
from numba import njit


@njit(inline="always")
def _robust_into(out, tau_at, rate_at, theta_s, s, eps0, gamma, lo, hi, delta, h):
    """Into ``out``: tau_s = theta_s tanh(s / eps0) (n) at ``tau_at``, theta_s' = Proj(theta_s, Gs s^T tanh(s / eps0))
    (h = 0), or the sampled step clip(theta_s + h theta_s', lo - delta, hi + delta) (h > 0 [s]), at ``rate_at``.
    math.tanh: the function numba's np.tanh calls on a float, without the ufunc's typing."""
    drive = 0.0
    for j in range(s.size):
        t = math.tanh(s[j] / eps0)
        out[tau_at + j] = theta_s * t
        drive += s[j] * t
    raw = gamma * drive
    if theta_s > hi and raw > 0.0:
        raw *= 1.0 + (hi - theta_s) / delta
    elif theta_s < lo and raw < 0.0:
        raw *= 1.0 + (theta_s - lo) / delta
    if h != 0.0:
        raw = min(max(theta_s + h * raw, lo - delta), hi + delta)
    out[rate_at] = raw


@njit(cache=True)
def robust_pass(theta_s, s, eps0, gamma, lo, hi, delta, h):
    """(tau_s = theta_s tanh(s / eps0) (n), then theta_s' = Proj(theta_s, Gs s^T tanh(s / eps0)) at h = 0, or the
    sampled step clip(theta_s + h theta_s', lo - delta, hi + delta) at a tick of h > 0 [s])."""
    out = np.empty(s.size + 1)
    _robust_into(out, 0, s.size, theta_s, s, eps0, gamma, lo, hi, delta, h)
    return out
