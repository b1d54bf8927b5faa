"""The home posture an arm is given when a scenario names none: the posture where a per-joint controller sees
the arm best, that is, where the least of each joint's load comes from the other joints' motion."""

from collections.abc import Callable

import numpy as np

HOME_SEARCH_HALF_RANGE = np.pi / 2  # [rad] the search stays within +-pi/2 of the zero configuration
HOME_SEARCH_SAMPLES = 300
HOME_SEARCH_SEED = 0


def gravity_jacobian(gravity: Callable, q, step: float = 1e-6) -> np.ndarray:
    """dG/dq [N m/rad] by forward differences."""
    q = np.asarray(q, dtype=float)
    g0 = gravity(q)
    columns = []
    for i in range(q.size):
        dq = np.zeros(q.size)
        dq[i] = step
        columns.append((gravity(q + dq) - g0) / step)
    return np.column_stack(columns)


def cross_coupling(M: np.ndarray, dG: np.ndarray, amplitude, peak_acceleration) -> np.ndarray:
    """Per joint j, the torque that the other joints' motion along the reference puts on it, over the torque
    of its own motion: sum_{i != j} (|M_ji| A_i + |dg_j/dq_i| a_i) / (M_jj A_j), with a the amplitude [rad]
    and A the peak acceleration [rad/s^2]. A per-joint controller sees only its own joint's state, so this
    is the share of the load it must treat as disturbance: 0 for a decoupled arm."""
    amplitude = np.asarray(amplitude, dtype=float)
    A = np.asarray(peak_acceleration, dtype=float)
    other = np.abs(M) * A + np.abs(dG) * amplitude
    np.fill_diagonal(other, 0.0)
    return other.sum(axis=1) / np.maximum(np.diag(M) * A, 1e-12)


def home_cost(q, mass_matrix: Callable, gravity: Callable, amplitude, peak_acceleration, effort) -> float:
    """The worst ``cross_coupling`` at q and at the reference's two extremes q +- amplitude, plus the largest
    gravity torque at q as a fraction of its joint's effort limit."""
    worst = max(cross_coupling(mass_matrix(x), gravity_jacobian(gravity, x), amplitude, peak_acceleration).max()
                for x in (q - amplitude, q, q + amplitude))
    return float(worst + np.max(np.abs(gravity(q)) / effort))


def least_coupled_home(mass_matrix: Callable, gravity: Callable, lower, upper, amplitude, peak_acceleration,
                       effort) -> np.ndarray:
    """[rad] argmin of ``home_cost`` (A [rad/s^2] the reference's peak acceleration) over the joint limits shrunk by the amplitude (so the reference stays
    inside them) and |q_j| <= HOME_SEARCH_HALF_RANGE: a seeded uniform draw, then coordinate steps halved
    down to 0.02 rad. Deterministic for a given arm. ``effort`` [N m] is inf-free (inf replaced by the
    caller)."""
    amplitude = np.asarray(amplitude, dtype=float)
    lo = np.maximum(np.asarray(lower, dtype=float) + amplitude, -HOME_SEARCH_HALF_RANGE)
    hi = np.minimum(np.asarray(upper, dtype=float) - amplitude, HOME_SEARCH_HALF_RANGE)
    lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)

    def cost(q):
        return home_cost(q, mass_matrix, gravity, amplitude, peak_acceleration, effort)

    best = np.clip(np.zeros(lo.size), lo, hi)
    best_cost = cost(best)
    for q in np.random.default_rng(HOME_SEARCH_SEED).uniform(lo, hi, (HOME_SEARCH_SAMPLES, lo.size)):
        c = cost(q)
        if c < best_cost:
            best, best_cost = q, c
    step = 0.2
    while step > 0.02:
        improved = False
        for j in range(lo.size):
            for delta in (-step, step):
                q = best.copy()
                q[j] = np.clip(q[j] + delta, lo[j], hi[j])
                c = cost(q)
                if c < best_cost:
                    best, best_cost, improved = q, c, True
        if not improved:
            step /= 2
    return best
