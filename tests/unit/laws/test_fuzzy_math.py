"""Drake-free maths: membership functions, fuzzy basis, projection, Lyapunov P."""

import itertools

import numpy as np
import pytest

from afofc_drake.laws.adaptation import lyapunov_P, project
from afofc_drake.laws.fuzzy import FuzzyBasis, MembershipFunction, gauss, paper_basis, sig
from afofc_drake.validation import InputError


def brute_force_xi(basis, x):
    """Loop over every rule: product of memberships, then divide by the sum over rules."""
    products = []
    for combo in itertools.product(*[range(k) for k in basis.shape]):
        products.append(np.prod([basis.sets[i][a](x[i]) for i, a in enumerate(combo)]))
    products = np.array(products)
    return products / products.sum()


def test_paper_membership_values_at_hand_computed_points():
    # gauss(0.5; 0.5, 0.3) = 1; gauss(0.8; 0.5, 0.3) = e^-1; sig(-0.75; -0.75, 0.1) = 1/2
    assert gauss(0.5, 0.5, 0.3) == 1.0
    assert gauss(0.8, 0.5, 0.3) == pytest.approx(np.exp(-1.0), abs=1e-15)
    assert sig(-0.75, -0.75, 0.1) == pytest.approx(0.5, abs=1e-15)
    # sig(-0.85; -0.75, 0.1) = 1/(1 + e^-1): the left set rises towards -inf
    assert sig(-0.85, -0.75, 0.1) == pytest.approx(1 / (1 + np.exp(-1.0)), abs=1e-15)
    # the right set sig(q; 0.75, -0.1) rises towards +inf
    assert sig(0.85, 0.75, -0.1) == pytest.approx(1 / (1 + np.exp(-1.0)), abs=1e-15)
    basis = paper_basis()
    velocity_sets = basis.sets[2]
    assert velocity_sets[1](-0.3) == pytest.approx(np.exp(-1.0), abs=1e-15)  # gauss(-0.3; -0.75, 0.45)
    assert velocity_sets[4](1.13) == pytest.approx(0.5, abs=1e-15)


def test_sigmoid_does_not_overflow():
    with np.errstate(over="raise"):
        assert sig(1e6, 0.0, 0.1) == 0.0
        assert sig(-1e6, 0.0, 0.1) == 1.0


def test_paper_basis_layout():
    basis = paper_basis()
    assert basis.num_rules == 625 and basis.shape == (5, 5, 5, 5)
    # At q1 = 0.5 (the peak of set 3 of q1), the mass of rules with a = 3 is largest.
    xi = basis(np.array([0.5, 0.0, 0.0, 0.0])).reshape(5, 5, 5, 5)
    per_q1_set = xi.sum(axis=(1, 2, 3))
    assert np.argmax(per_q1_set) == 3
    per_q2_set = xi.sum(axis=(0, 2, 3))
    assert np.argmax(per_q2_set) == 2


def test_xi_equals_brute_force_and_is_a_partition_of_unity():
    basis = paper_basis()
    rng = np.random.default_rng(0)
    for _ in range(20):
        x = np.concatenate([rng.uniform(-1.5, 1.5, 2), rng.uniform(-3, 3, 2)])
        xi = basis(x)
        assert np.all(xi >= 0)
        assert abs(xi.sum() - 1) < 1e-12
        np.testing.assert_allclose(xi, brute_force_xi(basis, x), rtol=0, atol=1e-12)


def test_xi_uneven_grid_equals_brute_force():
    basis = FuzzyBasis([[MembershipFunction("gauss", 0, 1), MembershipFunction("sig", 0.5, -0.2)],
                        [MembershipFunction("gauss", c, 0.5) for c in (-1, 0, 1)]])
    x = np.array([0.2, 0.4])
    np.testing.assert_allclose(basis(x), brute_force_xi(basis, x), atol=1e-12)
    assert basis(x).reshape(2, 3).shape == (2, 3)


def test_xi_odd_number_of_equal_inputs_equals_brute_force():
    from afofc_drake.laws.fuzzy import paper_position_sets

    basis = FuzzyBasis([paper_position_sets()] * 3)  # batched tree level, then an odd leftover
    x = np.array([0.1, -0.6, 0.9])
    np.testing.assert_allclose(basis(x), brute_force_xi(basis, x), atol=1e-12)


def test_xi_far_outside_every_set_stays_finite():
    basis = paper_basis()
    xi = basis(np.array([0.1, -0.2, 50.0, -50.0]))
    assert np.all(np.isfinite(xi)) and abs(xi.sum() - 1) < 1e-12
    # Only Gaussians: every membership of the input underflows to 0, xi must still be defined.
    narrow = FuzzyBasis([[MembershipFunction("gauss", c, 0.1) for c in (-1, 0, 1)]])
    xi = narrow(np.array([50.0]))
    assert np.all(np.isfinite(xi)) and abs(xi.sum() - 1) < 1e-12
    assert np.argmax(xi) == 2  # the nearest set wins


def test_xi_rejects_wrong_size():
    with pytest.raises(InputError, match="4 entries"):
        paper_basis()(np.zeros(3))


@pytest.mark.parametrize("kind,width", [("gauss", 0.0), ("gauss", -1.0), ("sig", 0.0)])
def test_bad_membership_width(kind, width):
    with pytest.raises(InputError, match="width"):
        MembershipFunction(kind, 0.0, width)


def test_projection_passes_rate_inside_and_stops_on_outer_edge():
    lo, hi, delta = -1.0, 2.0, 0.1
    theta = np.array([-1.0, 0.0, 2.0, 1.5])
    rate = np.array([-3.0, 5.0, 4.0, -2.0])
    np.testing.assert_array_equal(project(theta, rate, lo, hi, delta), rate)
    # on the outer edges an outward rate is zero, an inward one passes
    edge = np.array([hi + delta, lo - delta, hi + delta, lo - delta])
    out = project(edge, np.array([1.0, -1.0, -1.0, 1.0]), lo, hi, delta)
    np.testing.assert_allclose(out, [0.0, 0.0, -1.0, 1.0], atol=1e-12)
    # halfway through the boundary layer the outward rate is halved
    assert project(np.array([hi + delta / 2]), np.array([2.0]), lo, hi, delta)[0] == pytest.approx(1.0)


def test_projection_keeps_theta_in_the_widened_box():
    rng = np.random.default_rng(42)
    lo, hi, delta, dt = -10.0, 10.0, 0.1, 1e-4
    theta = rng.uniform(lo, hi, 50)
    worst_low, worst_high = np.inf, -np.inf
    for _ in range(20000):
        # "Small steps": dt |rate| / delta <= 0.5, so Euler cannot jump over the boundary layer.
        rate = np.clip(rng.normal(0.0, 1.0, 50) * 300.0 + 200.0 * np.sign(rng.normal(size=50)), -500, 500)
        theta = theta + dt * project(theta, rate, lo, hi, delta)
        worst_low, worst_high = min(worst_low, theta.min()), max(worst_high, theta.max())
    assert worst_low >= lo - delta - 1e-9 and worst_high <= hi + delta + 1e-9
    assert worst_high > hi or worst_low < lo, "the test should reach the boundary layer"


def test_lyapunov_P_solves_the_equation_and_is_positive_definite():
    KP, KD = np.diag([150.0, 150.0]), np.diag([120.0, 120.0])
    Q = np.eye(4)
    P = lyapunov_P(KP, KD, Q)
    n = 2
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-KP, -KD]])
    np.testing.assert_allclose(A.T @ P + P @ A + Q, 0.0, atol=1e-10)
    assert np.linalg.eigvalsh(P).min() > 0
    # scalar closed form for one joint: p12 = 1/(2 kp), p22 = (1 + 2 p12)/(2 kd), p11 = kp p22 + kd p12
    p12 = 1 / (2 * 150.0)
    p22 = (1 + 2 * p12) / (2 * 120.0)
    np.testing.assert_allclose([P[0, 2], P[2, 2], P[0, 0]], [p12, p22, 150 * p22 + 120 * p12], rtol=1e-10)


def test_lyapunov_rejects_non_hurwitz():
    with pytest.raises(InputError, match="Hurwitz"):
        lyapunov_P(np.diag([150.0, -1.0]), np.diag([120.0, 120.0]), np.eye(4))
    with pytest.raises(InputError, match="Q"):
        lyapunov_P(np.eye(2), np.eye(2), -np.eye(4))


def test_the_additive_basis_is_every_joints_own_basis_side_by_side_over_n_and_a_partition_of_unity():
    from afofc_drake.laws.fuzzy import AdditiveBasis, PerJointBasis

    n, home = 3, np.array([0.2, -1.0, 0.5])
    additive, per_joint = AdditiveBasis(n, home), PerJointBasis(n, home)
    rng = np.random.default_rng(3)
    for _ in range(20):
        x = rng.uniform(-3, 3, 2 * n)
        xi = additive(x)
        assert xi.shape == (25 * n,) and additive.num_rules == 25 * n
        np.testing.assert_allclose(xi.reshape(n, 25), per_joint(x) / n, rtol=1e-14)
        assert abs(xi.sum() - 1.0) < 1e-12  # so |Theta^T xi| <= max |Theta|, the paper's S1 bound
        # joint 0's block moves with joint 0's state alone
        moved = x.copy()
        moved[1], moved[n + 1] = moved[1] + 0.7, moved[n + 1] - 0.4
        np.testing.assert_array_equal(additive(moved)[:25], xi[:25])
        assert not np.allclose(additive(moved)[25:50], xi[25:50])
