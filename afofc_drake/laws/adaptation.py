"""Projection for the adaptive laws and the Lyapunov matrix P of eq. (5). Plain numpy (+ Drake's solver)."""

from __future__ import annotations

import numpy as np
from pydrake.math import RealContinuousLyapunovEquation

from afofc_drake.validation import InputError, require_positive_definite


def check_box(name: str, lo: float, hi: float, delta: float, initial_name: str, initial) -> None:
    """lo < hi and delta > 0, all finite, and every initial value in [lo, hi]."""
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise InputError(f"{name}: the box needs finite lo < hi, got lo = {lo!r}, hi = {hi!r}")
    if not (np.isfinite(delta) and delta > 0):
        raise InputError(f"{name}: delta must be > 0, got {delta!r}")
    initial = np.asarray(initial, dtype=float)
    if not np.all((initial >= lo) & (initial <= hi)):
        raise InputError(f"{name}.{initial_name} must lie in its box [lo, hi] = [{lo}, {hi}]")


def warm_consequents(holding, budget, lo: float, hi: float) -> np.ndarray:
    """c (n) [N m]: joint j's consequents all at c_j make its fuzzy output c_j wherever x is (xi sums to one), and
    b_j c_j = u_j, the unscaled torque u = K^-1 G(q_home) that holds the arm at home [N m] (``holding``; b, the
    per-joint ``budget`` factor), clipped into the box [lo, hi]."""
    return np.clip(np.asarray(holding, dtype=float) / np.asarray(budget, dtype=float), lo, hi)


def constant_columns(values, num_rules: int) -> np.ndarray:
    """Theta (R n, column by column, as the laws hold it) whose column j is ``values[j]`` in every row."""
    return np.repeat(np.asarray(values, dtype=float), num_rules)


def box_bound(lo: float, hi: float, delta: float) -> float:
    """max |theta| over [lo - delta, hi + delta], where projection keeps theta."""
    return max(abs(lo), abs(hi)) + delta


def project(theta, rate, lo, hi, delta):
    """The paper's projection of ``rate`` (already multiplied by the gain) at ``theta``.

    Inside [lo, hi] the rate passes unchanged; beyond hi an outward rate is scaled by
    1 + (hi - theta)/delta (zero on the outer edge hi + delta), and symmetrically below lo, so a
    parameter starting in the box stays in [lo - delta, hi + delta].
    """
    theta = np.asarray(theta, dtype=float)
    rate = np.asarray(rate, dtype=float)
    if theta.min() >= lo and theta.max() <= hi:
        return rate  # the common case in a run: everything inside the box
    scale = np.ones_like(theta)
    above = (theta > hi) & (rate > 0)
    below = (theta < lo) & (rate < 0)
    scale = np.where(above, 1.0 + (hi - theta) / delta, scale)
    scale = np.where(below, 1.0 + (theta - lo) / delta, scale)
    return scale * rate


def project_scalar(theta: float, rate: float, lo: float, hi: float, delta: float) -> float:
    """``project`` for one parameter, in plain floats (the robust term's theta_s)."""
    if theta > hi and rate > 0:
        return (1.0 + (hi - theta) / delta) * rate
    if theta < lo and rate < 0:
        return (1.0 + (theta - lo) / delta) * rate
    return rate


def projected_step(theta, projected_rate, h: float, lo: float, hi: float, delta: float) -> np.ndarray:
    """One sampled-data tick of a projected law: theta + h rate, clipped to [lo - delta, hi + delta].

    In continuous time the projection alone keeps theta in the widened box; an explicit step of
    length h can overshoot the boundary layer's outer edge, so the clip makes the bound hold at every
    tick by construction (it acts only where h |rate| exceeds the distance to that edge).
    """
    stepped = np.asarray(theta, dtype=float) + h * np.asarray(projected_rate, dtype=float)
    # np.clip's Python wrapper costs more than the two ufuncs on a 1250-vector.
    return np.minimum(np.maximum(stepped, lo - delta, out=stepped), hi + delta, out=stepped)


def projected_step_scalar(theta: float, projected_rate: float, h: float, lo: float, hi: float, delta: float) -> float:
    """``projected_step`` for one parameter, in plain floats (the robust term's theta_s)."""
    return min(max(theta + h * projected_rate, lo - delta), hi + delta)


def error_dynamics(KP, KD) -> tuple[np.ndarray, np.ndarray]:
    """A = [[0, I], [-KP, -KD]], B = [[0], [I]] of the tracking error e = (e1, e2), eq. (4)."""
    KP = np.atleast_2d(np.asarray(KP, dtype=float))
    KD = np.atleast_2d(np.asarray(KD, dtype=float))
    n = KP.shape[0]
    if KP.shape != (n, n) or KD.shape != (n, n):
        raise InputError(f"KP and KD must both be {n}x{n}, got {KP.shape} and {KD.shape}")
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-KP, -KD]])
    B = np.vstack([np.zeros((n, n)), np.eye(n)])
    return A, B


def lyapunov_P(KP, KD, Q) -> np.ndarray:
    """P > 0 with A^T P + P A = -Q, eq. (5). Raises if A is not Hurwitz or Q is not PD."""
    A, _ = error_dynamics(KP, KD)
    Q = require_positive_definite("Q", Q)
    if Q.shape != A.shape:
        raise InputError(f"Q must be {A.shape[0]}x{A.shape[0]}, got {Q.shape}")
    if np.max(np.linalg.eigvals(A).real) >= 0:
        raise InputError("A = [[0, I], [-KP, -KD]] must be Hurwitz (KP, KD positive definite)")
    P = RealContinuousLyapunovEquation(A, Q)
    return 0.5 * (P + P.T)
