"""s = phi_g0 B^T P e, the paper's adaptation signal (eq. (8)): its matrix, for a Drake MatrixGain."""

from __future__ import annotations

import numpy as np

from afofc_drake.laws.adaptation import error_dynamics, lyapunov_P
from afofc_drake.validation import require_positive


def sliding_gain_matrix(KP, KD, Q, phi_g0: float) -> np.ndarray:
    """phi_g0 B^T P (n x 2n), P from A^T P + P A = -Q."""
    require_positive("phi_g0", phi_g0)
    _, B = error_dynamics(KP, KD)
    return phi_g0 * B.T @ lyapunov_P(KP, KD, Q)
