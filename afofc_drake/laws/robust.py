"""The robust term's arithmetic, tau_s = theta_s tanh(s / eps0) (Section III)."""

import numpy as np


def robust_torque(theta_s: float, s, eps0: float) -> np.ndarray:
    """tau_s = theta_s tanh(s / eps0) [N m], elementwise in s."""
    return theta_s * np.tanh(np.asarray(s) / eps0)
