"""The per-unit-inertia scale, the reference's peaks and the home search, against closed forms."""

import numpy as np
import pytest

from afofc_drake.laws.home import cross_coupling, gravity_jacobian, least_coupled_home
from afofc_drake.laws.joint_scale import (
    adaptation_gains,
    budget_factor,
    effort_cap,
    impedance_inertia,
    joint_load,
    mass_matrix_scale_load,
    per_unit_inertia_scale,
    per_unit_mass_matrix_scale,
    square_wave_peak_acceleration,
    square_wave_peak_velocity,
)
from afofc_drake.laws.reference import filtered_square_wave
from afofc_drake.scenario import SquareWave


def test_the_reference_peaks_match_the_closed_form_sampled_finely():
    params = SquareWave(period=8.0, amplitude=[0.5, 0.2], offset=[0.0, 0.0], wn=2.0)
    t = np.linspace(0.0, 16.0, 160001)
    v = filtered_square_wave(t, params, derivative=True)
    a = np.gradient(v, t, axis=0)
    # Bounds, reached when the filter has settled before a jump: at wn T/2 = 8 it is 0.3 % short of settled.
    peak_v, bound_v = np.abs(v).max(axis=0), square_wave_peak_velocity(params.amplitude, params.wn)
    assert np.all(peak_v <= bound_v), (peak_v, bound_v)
    np.testing.assert_allclose(peak_v, bound_v, rtol=5e-3)
    # q_d'' jumps at each step; its finite difference straddles the jump, so only the size is compared.
    np.testing.assert_allclose(np.abs(a).max(axis=0), square_wave_peak_acceleration(params.amplitude, params.wn),
                               rtol=5e-3)


def test_the_load_and_the_budget_factor_in_closed_form():
    inertia = np.array([2.62, 0.5, 0.001])
    load = joint_load(inertia, gravity_over_range=[10.0, 60.0, 0.0], damping=[0.0, 0.0, 2.0], peak_velocity=0.5,
                      peak_acceleration=4.0)
    np.testing.assert_allclose(load, [10 + 2.62 * 4, 60 + 0.5 * 4, 1.0 + 0.004])
    k = per_unit_inertia_scale(inertia, reference_inertia=2.62)
    np.testing.assert_allclose(k, inertia / 2.62)
    b = budget_factor(load, k, fuzzy_bound=100.0, robust_bound=50.0, load_margin=2.0)
    # joint 1: 2 x 20.48 / 1 = 41 N m < S2 + S1: no widening; joint 2: (2 x 62 / k2 - 50) / 100; joint 3 likewise
    np.testing.assert_allclose(b, [1.0, (2 * 62 / k[1] - 50) / 100, (2 * 1.004 / k[2] - 50) / 100])
    assert np.all(k * (b * 100.0 + 50.0) >= 2.0 * load - 1e-9)  # every budget covers twice its load
    # A share of each effort limit on top (none where a joint declares no limit): joint 1 now needs widening too.
    effort = np.array([300.0, 100.0, np.inf])
    b2 = budget_factor(load, k, 100.0, 50.0, 2.0, effort=effort, effort_margin=0.5)
    np.testing.assert_allclose(b2, [(2 * 20.48 + 150.0 - 50) / 100, (2 * 62 + 50.0) / k[1] / 100 - 0.5, b[2]])
    assert np.all(k * (b2 * 100.0 + 50.0) >= 2.0 * load + 0.5 * np.where(np.isfinite(effort), effort, 0) - 1e-9)


def test_the_mass_matrix_scale_gives_every_joint_direction_the_same_loop_gain_at_home():
    """M^-1 K = I / M_ref (a diagonal k = 1 / (M^-1)_jj only normalises M^-1 diag(k)'s diagonal: its eigenvalues
    spread where the joints couple)."""
    M = np.array([[2.0, 1.2, 0.0], [1.2, 1.0, 0.3], [0.0, 0.3, 0.1]])
    K = per_unit_mass_matrix_scale(M, reference_inertia=2.62)
    np.testing.assert_allclose(np.linalg.solve(M, K), np.eye(3) / 2.62, atol=1e-14)
    k = 1.0 / np.diag(np.linalg.inv(M)) / 2.62
    coupled = np.linalg.eigvals(np.linalg.solve(M, np.diag(k))).real * 2.62
    np.testing.assert_allclose(np.diag(np.linalg.solve(M, np.diag(k))), 1 / 2.62, rtol=1e-12)
    assert coupled.max() > 1.5 and coupled.min() < 0.5, coupled  # this M's coupling spreads them
    # Each joint's own share of its torque within its effort limit: effort_j / K_jj, for a matrix or diag(k)
    np.testing.assert_allclose(effort_cap(K, [10.0, 20.0, 3.0]), [10.0 / K[0, 0], 20.0 / K[1, 1], 3.0 / K[2, 2]])
    np.testing.assert_allclose(effort_cap(np.array([0.5, 2.0]), [10.0, np.inf]), [20.0, np.inf])


def test_the_load_under_the_mass_matrix_scale_in_closed_form():
    """u = K^-1 tau: gravity's worst corner, the damping through |K^-1| and M_ref q_d''; a diagonal M gives the
    per-joint load over k_j."""
    M, corners = np.diag([2.62, 0.5]), np.array([[10.0, -3.0], [-12.0, 2.0]])
    K = per_unit_mass_matrix_scale(M, 2.62)
    load = mass_matrix_scale_load(K, M, corners, damping=[0.0, 2.0], peak_velocity=0.5, peak_acceleration=4.0)
    per_joint = joint_load(np.diag(M), np.abs(corners).max(axis=0), [0.0, 2.0], 0.5, 4.0)
    np.testing.assert_allclose(load, per_joint / np.diag(K))
    # Coupled: gravity's u at each corner is K^-1 g (not |K^-1| |g|), the worst corner per joint
    M = np.array([[2.0, 1.0], [1.0, 1.0]])
    K = per_unit_mass_matrix_scale(M, 1.0)
    load = mass_matrix_scale_load(K, M, [[3.0, 2.0], [1.0, 1.0]], damping=[1.0, 0.0], peak_velocity=1.0,
                                  peak_acceleration=0.0)
    # K^-1 = [[1, -1], [-1, 2]]: u(g1) = (1, 1), u(g2) = (0, 1); damping (1, 0) through |K^-1|: (1, 1)
    np.testing.assert_allclose(load, [1.0 + 1.0, 1.0 + 1.0])
    # The acceleration through |K^-1 M|: M_ref q_d'' when K = M / M_ref, another K couples it
    a = np.array([4.0, 1.0])
    np.testing.assert_allclose(mass_matrix_scale_load(K / 2.0, M, np.zeros((1, 2)), [0, 0], 0.0, a), 2.0 * a)
    np.testing.assert_allclose(mass_matrix_scale_load(np.eye(2), M, np.zeros((1, 2)), [0, 0], 0.0, a),
                               np.abs(M) @ a)


def test_the_impedance_inertia_counts_the_damping_at_the_frequency():
    M = np.array([[2.0, 0.1], [0.1, 1e-4]])
    np.testing.assert_array_equal(impedance_inertia(M, [10.0, 2.0], 0.0), M)
    np.testing.assert_allclose(impedance_inertia(M, [10.0, 2.0], 20.0), M + np.diag([0.5, 0.1]))
    # Damping-dominated (D / M_jj = 2e4 1/s): the bound M + D / w is within sqrt(2) of |M (j w)^2 + D j w| / w^2
    w = 20.0
    exact = abs(-M[1, 1] * w**2 + 2.0j * w) / w**2
    assert exact <= impedance_inertia(M, [10.0, 2.0], w)[1, 1] <= np.sqrt(2) * exact


def test_cross_coupling_is_zero_for_a_decoupled_arm_and_the_off_diagonal_share_otherwise():
    A, a = np.array([4.0, 4.0]), np.array([0.5, 0.5])
    np.testing.assert_allclose(cross_coupling(np.diag([3.0, 0.1]), np.diag([5.0, 1.0]), a, A), [0.0, 0.0])
    M, dG = np.array([[2.0, 0.5], [0.5, 1.0]]), np.array([[0.0, 4.0], [0.0, 0.0]])
    # joint 1: (0.5 * 4 + 4 * 0.5) / (2 * 4); joint 2: (0.5 * 4) / (1 * 4)
    np.testing.assert_allclose(cross_coupling(M, dG, a, A), [0.5, 0.5])


def test_the_gravity_jacobian_of_a_pendulum():
    J = gravity_jacobian(lambda q: np.array([3.0 * np.sin(q[0]), 0.0]), np.array([0.4, 0.0]))
    np.testing.assert_allclose(J, [[3.0 * np.cos(0.4), 0.0], [0.0, 0.0]], atol=1e-5)


def test_the_home_search_finds_the_least_coupled_posture_of_a_known_arm():
    """M(q) = [[2, c], [c, 1]] with c = cos(q1 - 0.7): decoupled only at q1 = 0.7 +- pi/2; no gravity."""
    def mass_matrix(q):
        c = 0.9 * np.cos(q[0] - 0.7)
        return np.array([[2.0, c], [c, 1.0]])

    home = least_coupled_home(mass_matrix, lambda q: np.zeros(2), [-3.0, -3.0], [3.0, 3.0], [0.0, 0.0],
                              [4.0, 4.0], np.array([10.0, 10.0]))
    assert home[0] == pytest.approx(0.7 - np.pi / 2, abs=0.03), home


def test_the_home_search_keeps_the_reference_inside_the_limits():
    home = least_coupled_home(lambda q: np.eye(2), lambda q: np.array([q[0] - 2.0, 0.0]), [-1.0, -1.0], [1.0, 1.0],
                              [0.4, 0.4], [4.0, 4.0], np.array([1.0, 1.0]))
    assert np.all(np.abs(home) <= 0.6 + 1e-12), home
    assert home[0] == pytest.approx(0.6, abs=1e-9)  # gravity pulls it to the shrunk upper limit


def test_a_wider_box_equals_a_scaled_output_with_a_scaled_down_gain():
    """budget_factor's claim: project(b theta, b rate, b lo, b hi, b delta) = b project(theta, rate, lo, hi, delta),
    so Psi = b Theta with gain Gd and box b [lo, hi] moves exactly as b x (Theta with gain Gd / b, box [lo, hi])."""
    from afofc_drake.laws.adaptation import project

    rng = np.random.default_rng(3)
    theta = rng.uniform(-12.0, 12.0, 400)  # inside, in the boundary layer, and beyond it
    rate = rng.normal(0.0, 50.0, 400)
    for b in (1.7, 25.0):
        np.testing.assert_allclose(project(b * theta, b * rate, -10.0 * b, 10.0 * b, 0.5 * b),
                                   b * project(theta, rate, -10.0, 10.0, 0.5), rtol=1e-12, atol=1e-12)


def test_the_adaptation_follows_the_budget_by_the_share_asked():
    """Gd b^(r - 1): r = 0 the paper's law on a wider box (b Theta moves at Gd), r = 1 the same time to cross each
    box, r = 0.5 between (b Theta at Gd sqrt(b))."""
    b = np.array([1.0, 4.0, 16.0])
    np.testing.assert_array_equal(adaptation_gains(3e5, b, 0.0), 3e5 / b)
    np.testing.assert_allclose(adaptation_gains(3e5, b, 1.0), [3e5, 3e5, 3e5], rtol=1e-15)
    np.testing.assert_allclose(b * adaptation_gains(3e5, b, 0.5), 3e5 * np.sqrt(b), rtol=1e-15)


@pytest.mark.parametrize("value", [-0.1, 1.5])
def test_a_share_outside_zero_to_one_is_refused_naming_its_field(value):
    from afofc_drake.scenario import load_scenario
    from afofc_drake.validation import InputError

    with pytest.raises(InputError, match=r"controller.fuzzy.rate_follows_budget must be in \[0, 1\]"):
        load_scenario("arm-sines-output-feedback", [f"controller.fuzzy.rate_follows_budget={value}"])
