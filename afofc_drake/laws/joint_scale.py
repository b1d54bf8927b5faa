"""The scale K of the fuzzy controller's torque, tau = K clip(tau_d + tau_s, -S, S): per joint (K = diag(k)) or
the home mass matrix (K = M(q_home) / M_ref)."""

import numpy as np


def square_wave_peak_acceleration(amplitude, wn: float) -> np.ndarray:
    """[rad/s^2] a bound on |q_d''| of the filtered square wave per joint: a jump of 2 a through the critically
    damped filter, whose step response's second derivative peaks at wn^2 per unit step (at the jump); reached
    when the filter has settled before the jump."""
    return 2.0 * np.abs(np.asarray(amplitude, dtype=float)) * wn**2


def square_wave_peak_velocity(amplitude, wn: float) -> np.ndarray:
    """[rad/s] a bound on |q_d'| of the filtered square wave per joint: wn^2 tau e^(-wn tau) peaks at wn / e per
    unit step, so a jump of 2 a gives 2 a wn / e (reached when the filter has settled before the jump)."""
    return 2.0 * np.abs(np.asarray(amplitude, dtype=float)) * wn / np.e


def joint_load(inertia, gravity_over_range, damping, peak_velocity, peak_acceleration) -> np.ndarray:
    """[N m] what joint j must hold along the reference: max |g_j| over its range, plus its joint damping
    at the peak velocity, plus M_jj at the peak acceleration (coupling left out: the per-joint structure
    does not see it)."""
    return (np.asarray(gravity_over_range, dtype=float) + np.asarray(damping, dtype=float) * peak_velocity
            + np.asarray(inertia, dtype=float) * peak_acceleration)


def per_unit_inertia_scale(inertia, reference_inertia: float) -> np.ndarray:
    """k_j = M_jj / M_ref: the gains, boxes and budget per unit of joint inertia (M_jj at the home posture
    [kg m^2], M_ref [kg m^2])."""
    return np.asarray(inertia, dtype=float) / reference_inertia


def per_unit_mass_matrix_scale(mass, reference_inertia: float) -> np.ndarray:
    """K = M(q_home) / M_ref (n x n): the plant's input matrix M^-1 K is I / M_ref at home, every joint direction
    the same loop gain (a per-joint scale leaves M^-1 diag(k)'s eigenvalues apart on a coupled arm). M [kg m^2]."""
    return np.asarray(mass, dtype=float) / reference_inertia


def effort_cap(scale, effort) -> np.ndarray:
    """[N m] S_j <= effort_j / K_jj (before the scale; K n x n, or k (n) for diag(k)): joint j's own share of its
    torque within its effort limit. Under a full K the other joints' u_i add K_ji u_i, which the actuation's
    limit clamps; capping at effort_j / sum_i |K_ji| instead starves the Panda's joints of the budget they hold
    gravity with (measured: docs, smooth torque)."""
    scale = np.asarray(scale, dtype=float)
    return np.asarray(effort, dtype=float) / (np.diag(scale) if scale.ndim == 2 else scale)


def budget_factor(load, k, fuzzy_bound: float, robust_bound: float, load_margin: float, effort=None,
                  effort_margin: float = 0.0) -> np.ndarray:
    """b_j >= 1, the factor on joint j's fuzzy box such that its budget k_j (b_j S1 + S2) covers
    ``load_margin`` x its load [N m] (``joint_load``), plus ``effort_margin`` x its effort limit ``effort`` [N m]
    (a share kept for what no model gives: disturbance, payload; none where the limit is inf).

    Scaling joint j's fuzzy output by b_j and its adaptation gain by 1 / b_j is the same loop as widening its
    consequent box b_j times (Psi_j = b_j Theta_j obeys Psi_j' = Gd xi s_j, box b_j [lo, hi]): the budget grows,
    the adaptation's speed does not. A joint whose load per unit of inertia is large (gravity, damping) so
    keeps the budget it needs without stiffer gains. S1, S2 [N m] are the fuzzy and robust bounds."""
    load = np.asarray(load, dtype=float)
    spare = np.zeros_like(load) if effort is None else np.where(np.isfinite(effort), effort, 0.0) * effort_margin
    need = (load_margin * load + spare) / np.asarray(k, dtype=float)
    return np.maximum(1.0, (need - robust_bound) / fuzzy_bound)


def adaptation_gains(gamma: float, budget, rate_follows_budget: float) -> np.ndarray:
    """[-] joint j's adaptation gain Gd b_j^(r - 1) for its fuzzy output scaled by its budget factor b_j
    (``budget_factor``), r = ``rate_follows_budget`` in [0, 1]: Psi_j = b_j Theta_j then moves at Gd b_j^r. r = 0: at
    Gd on every joint, whatever its box (the paper's law on a box b_j times wider); r = 1: b_j Gd, the same time to
    cross its box on every joint; between, a joint whose box the budget widened adapts faster, not as much faster."""
    budget = np.asarray(budget, dtype=float)
    if rate_follows_budget == 0:
        return gamma * (1.0 / budget)  # as the law has always been written: the presets' numbers to the last bit
    return gamma * budget ** (float(rate_follows_budget) - 1.0)


def mass_matrix_scale_load(scale, mass, gravity_at_corners, damping, peak_velocity, peak_acceleration) -> np.ndarray:
    """[N m] what u_j must hold under tau = K u (``per_unit_mass_matrix_scale``): u = K^-1 tau, so gravity needs
    max over the corners of |K^-1 g(q)|, the joint damping |K^-1| |D q'| at the peak velocity, and the reference's
    acceleration |K^-1 M| |q_d''| (M_ref |q_d''| where K = M / M_ref). A light distal joint whose column of M^-1
    is large so gets the budget the proximal joints' gravity asks of it. ``gravity_at_corners`` (c x n), M the
    home mass matrix [kg m^2]."""
    inverse = np.linalg.inv(np.asarray(scale, dtype=float))
    gravity = np.max(np.abs(np.asarray(gravity_at_corners, dtype=float) @ inverse.T), axis=0)
    friction = np.abs(inverse) @ (np.asarray(damping, dtype=float) * np.asarray(peak_velocity, dtype=float))
    acceleration = np.broadcast_to(np.asarray(peak_acceleration, dtype=float), inverse.shape[:1])
    inertial = np.abs(inverse @ np.asarray(mass, dtype=float)) @ acceleration
    return gravity + friction + inertial


def impedance_inertia(mass, damping, frequency: float) -> np.ndarray:
    """[kg m^2] M + diag(D) / w: the inertia a joint's torque meets at the frequency w [rad/s] when its damping D
    [N m s/rad] is counted as inertia (|M s^2 + D s| / w^2 <= M + D / w at s = j w). A light joint whose file
    declares a stiff damping (the xArm7's and Z1's wrists: D / M_jj above 1e3 1/s) is damping-dominated: scaled by
    M_jj alone its loop is orders of magnitude slower than the others'. w = 0: M unchanged."""
    mass = np.asarray(mass, dtype=float)
    return mass if frequency == 0 else mass + np.diag(np.asarray(damping, dtype=float)) / frequency
