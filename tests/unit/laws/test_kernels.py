"""The compiled parts (``laws.controller_kernel``) against the numpy definition (``laws.fuzzy``, ``laws.adaptation``,
``laws.robust``), to 1e-12, at random inputs (far outside every set too)."""

import numpy as np
import pytest
from numba import njit

from afofc_drake.laws import controller_kernel
from afofc_drake.laws.adaptation import project, project_scalar, projected_step, projected_step_scalar
from afofc_drake.laws.fuzzy import (
    GAUSS,
    SIG,
    AdditiveBasis,
    FuzzyBasis,
    MembershipFunction,
    PerJointBasis,
    paper_basis,
)
from afofc_drake.laws.kernel_records import basis_record, law_record, robust_record, workspace
from afofc_drake.laws.robust import robust_torque

TOL = 1e-12
RNG = np.random.default_rng(19)


@njit
def _basis_values(x, basis, work):
    """xi(x) as the passes compute it: ``memberships`` then ``rule_products``, a copy of the workspace's xi."""
    controller_kernel.memberships(work.mu, x, 0, basis)
    controller_kernel.rule_products(work, basis)
    return work.xi.copy()


def _xi(basis, x):
    record = basis_record(basis)
    n = basis.n if hasattr(basis, "n") else 1
    return _basis_values(np.asarray(x, dtype=float), record, workspace(record, n))


def _inputs(num_inputs: int, count: int = 40) -> list[np.ndarray]:
    """Near the sets, and far outside them (where memberships underflow and the log domain takes over)."""
    near = [RNG.uniform(-2.0, 2.0, num_inputs) for _ in range(count)]
    far = [RNG.uniform(-2.0, 2.0, num_inputs) * np.where(RNG.random(num_inputs) < 0.5, 1.0, 1e3)
           for _ in range(count)]
    return near + far + [np.full(num_inputs, 1e6), np.full(num_inputs, -1e6), np.zeros(num_inputs)]


@pytest.mark.parametrize("basis", [
    paper_basis(2), paper_basis(1, home=[0.3]), paper_basis(3),
    FuzzyBasis([[MembershipFunction(GAUSS, 0.0, 0.2), MembershipFunction(SIG, 0.5, -0.1)],
                [MembershipFunction(GAUSS, -1.0, 0.5), MembershipFunction(GAUSS, 0.0, 0.5),
                 MembershipFunction(SIG, 1.0, -0.3)]]),
], ids=["paper-2", "paper-1-shifted", "paper-3", "uneven-2x3"])
def test_compiled_full_grid_equals_the_numpy_basis(basis):
    worst = max(np.max(np.abs(_xi(basis, x) - basis(x))) for x in _inputs(basis.num_inputs))
    assert worst < TOL, f"max |xi_compiled - xi_numpy| = {worst:.2e}"


@pytest.mark.parametrize("kind,n", [(PerJointBasis, 1), (PerJointBasis, 6), (AdditiveBasis, 1), (AdditiveBasis, 7)])
def test_compiled_per_joint_and_additive_bases_equal_the_numpy_basis(kind, n):
    basis = kind(n, home=RNG.uniform(-1.5, 1.5, n))
    # the compiled per-joint basis is n rows of R side by side, the additive one row shared by every joint
    worst = max(np.max(np.abs(_xi(basis, x) - basis(x).reshape(-1))) for x in _inputs(2 * n))
    assert worst < TOL, f"max |xi_compiled - xi_numpy| = {worst:.2e}"


def test_far_outside_inputs_still_give_a_normalised_basis():
    xi = _xi(paper_basis(2), np.array([1e8, -1e8, 3e5, 0.0]))
    assert np.all(np.isfinite(xi)) and abs(xi.sum() - 1.0) < 1e-12


@pytest.mark.parametrize("basis", [paper_basis(2), PerJointBasis(3, home=[0.1, -0.2, 0.3]),
                                   AdditiveBasis(3, home=[0.1, -0.2, 0.3])], ids=["grid", "per-joint", "additive"])
def test_compiled_law_and_torque_equal_numpy_inside_and_beyond_the_box(basis):
    """``fuzzy_pass``: tau_d = Theta^T xi and ``adaptation.project`` of Gd_j s_j xi (h = 0), ``projected_step`` of it
    (a tick of h > 0)."""
    n, R, lo, hi, delta = (basis.n if hasattr(basis, "n") else 2), basis.num_rules, -2.0, 2.0, 0.5
    record = basis_record(basis)
    for x in _inputs(basis.num_inputs, count=15):
        xi = np.broadcast_to(basis(x), (n, R)) if not isinstance(basis, PerJointBasis) else basis(x)
        theta = RNG.uniform(lo - delta, hi + delta, n * R)  # some inside, some in the boundary layer
        s = RNG.normal(size=n) * 10.0 ** RNG.integers(-3, 3)
        gamma = RNG.uniform(1e3, 1e6, n)
        rate = project(theta, ((gamma * s)[:, None] * xi).reshape(-1), lo, hi, delta)
        torque = np.einsum("jr,jr->j", theta.reshape(n, R), xi)
        scale = max(1.0, np.max(np.abs(rate)))
        for h, expected in ((0.0, rate), (1e-3, projected_step(theta, rate, 1e-3, lo, hi, delta))):
            out = np.empty(n + n * R)
            controller_kernel.fuzzy_pass(out, x, theta, s, record, law_record(gamma, lo, hi, delta, h),
                                         workspace(record, n))
            assert np.max(np.abs(out[:n] - torque)) < TOL
            assert np.max(np.abs(out[n:] - expected)) / scale < TOL


def test_the_compiled_robust_term_equals_numpy():
    """``robust_pass`` against ``robust_torque`` and ``project_scalar`` (h = 0) / ``projected_step_scalar`` (a tick)."""
    lo, hi, delta, eps0, gamma = -40.0, 40.0, 5.0, 0.002, 3e5
    rates, tick = np.empty(7), np.empty(7)
    for theta_s in (-44.0, -40.5, 0.0, 12.0, 41.0, 44.9):
        for _ in range(10):
            s = RNG.normal(size=6) * 10.0 ** RNG.integers(-5, 1)
            expected = project_scalar(theta_s, gamma * float(s @ np.tanh(s / eps0)), lo, hi, delta)
            controller_kernel.robust_pass(rates, theta_s, s, robust_record(eps0, gamma, lo, hi, delta, 0.0))
            assert np.max(np.abs(rates[:-1] - robust_torque(theta_s, s, eps0))) < TOL
            assert abs(rates[-1] - expected) <= TOL * max(1.0, abs(expected)), (rates[-1], expected)
            controller_kernel.robust_pass(tick, theta_s, s, robust_record(eps0, gamma, lo, hi, delta, 1e-3))
            assert np.array_equal(tick[:-1], rates[:-1])
            stepped = projected_step_scalar(theta_s, expected, 1e-3, lo, hi, delta)
            assert abs(tick[-1] - stepped) <= TOL * max(1.0, abs(expected))
