"""The robust term's arithmetic compiled with numba (``laws.kernel_cache`` loads it where a block calls it).

``robust_pass``, the kernel the systems call, computes what ``laws.robust.robust_torque`` and
``laws.adaptation.project_scalar`` / ``projected_step_scalar`` compute (tests/unit/laws/test_kernels.py holds it to
them to 1e-12), in one flat loop: numba's compile time grows fast with tuples between kernels (a pass through a
tuple-returning robust kernel took 8 to 11 s to compile with an empty cache, the flat one under 1 s).
"""

import numpy as np
from numba import njit


@njit(cache=True)
def robust_pass(theta_s, s, eps0, gamma, lo, hi, delta, h):
    """(tau_s = theta_s tanh(s / eps0) (n), then theta_s' = Proj(theta_s, Gs s^T tanh(s / eps0)) at h = 0, or the
    sampled step clip(theta_s + h theta_s', lo - delta, hi + delta) at a tick of h > 0 [s])."""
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

