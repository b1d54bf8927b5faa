"""The compiled kernels against their numpy references, to 1e-12, at random inputs (far outside every set too)."""

import numpy as np
import pytest

from afofc_drake.laws import kernels, robust_kernels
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
from afofc_drake.laws.robust import robust_torque

TOL = 1e-12
RNG = np.random.default_rng(19)


def _inputs(num_inputs: int, count: int = 40) -> list[np.ndarray]:
    """Near the sets, and far outside them (where memberships underflow and the log domain takes over)."""
    near = [RNG.uniform(-2.0, 2.0, num_inputs) for _ in range(count)]
    far = [RNG.uniform(-2.0, 2.0, num_inputs) * np.where(RNG.random(num_inputs) < 0.5, 1.0, 1e3)
           for _ in range(count)]
    return near + far + [np.full(num_inputs, 1e6), np.full(num_inputs, -1e6), np.zeros(num_inputs)]


@pytest.mark.parametrize("basis", [
    paper_basis(2), paper_basis(1, home=[0.3]),
    FuzzyBasis([[MembershipFunction(GAUSS, 0.0, 0.2), MembershipFunction(SIG, 0.5, -0.1)],
                [MembershipFunction(GAUSS, -1.0, 0.5), MembershipFunction(GAUSS, 0.0, 0.5),
                 MembershipFunction(SIG, 1.0, -0.3)]]),
], ids=["paper-2", "paper-1-shifted", "uneven-2x3"])
def test_compiled_full_grid_equals_the_numpy_basis(basis):
    compiled = kernels.CompiledBasis(basis)
    worst = 0.0
    for x in _inputs(basis.num_inputs):
        xi = compiled(x)
        assert xi.shape == (1, basis.num_rules)
        worst = max(worst, np.max(np.abs(xi[0] - basis(x))))
    assert worst < TOL, f"max |xi_compiled - xi_numpy| = {worst:.2e}"


@pytest.mark.parametrize("kind,n,shape", [(PerJointBasis, 1, (1, 25)), (PerJointBasis, 6, (6, 25)),
                                          (AdditiveBasis, 1, (25,)), (AdditiveBasis, 7, (175,))])
def test_compiled_per_joint_and_additive_bases_equal_the_numpy_basis(kind, n, shape):
    basis = kind(n, home=RNG.uniform(-1.5, 1.5, n))
    compiled = kernels.CompiledBasis(basis)
    worst = 0.0
    for x in _inputs(2 * n):
        xi = basis(x)
        assert xi.shape == shape
        # the compiled additive basis is one row shared by every joint, as a full grid's
        worst = max(worst, np.max(np.abs(compiled(x).reshape(shape) - xi)))
    assert worst < TOL, f"max |xi_compiled - xi_numpy| = {worst:.2e}"


def test_far_outside_inputs_still_give_a_normalised_basis():
    compiled = kernels.CompiledBasis(paper_basis(2))
    xi = compiled(np.array([1e8, -1e8, 3e5, 0.0]))
    assert np.all(np.isfinite(xi)) and abs(xi.sum() - 1.0) < 1e-12


@pytest.mark.parametrize("shared", [True, False])
def test_compiled_law_and_torque_equal_numpy_inside_and_beyond_the_box(shared):
    n, R, lo, hi, delta = 3, 25, -2.0, 2.0, 0.5
    for _ in range(30):
        xi = RNG.random((1 if shared else n, R))
        theta = RNG.uniform(lo - delta, hi + delta, n * R)  # some inside, some in the boundary layer
        s = RNG.normal(size=n) * 10.0 ** RNG.integers(-3, 3)
        gamma = RNG.uniform(1e3, 1e6, n)
        raw = ((gamma * s)[:, None] * np.broadcast_to(xi, (n, R))).reshape(-1)
        rate = project(theta, raw, lo, hi, delta)
        torque = np.einsum("jr,jr->j", theta.reshape(n, R), np.broadcast_to(xi, (n, R)))
        scale = max(1.0, np.max(np.abs(rate)))
        rates = kernels.fuzzy_rates(theta, s, gamma, xi, lo, hi, delta)
        assert np.max(np.abs(rates[:n] - torque)) < TOL
        assert np.max(np.abs(rates[n:] - rate)) / scale < TOL
        h = 1e-3
        tick = kernels.fuzzy_tick(theta, s, gamma, xi, lo, hi, delta, h)
        assert np.max(np.abs(tick[:n] - torque)) < TOL
        assert np.max(np.abs(tick[n:] - projected_step(theta, rate, h, lo, hi, delta))) < TOL * scale


def test_the_compiled_robust_term_equals_numpy():
    """``robust_pass`` against ``robust_torque`` and ``project_scalar`` (h = 0) / ``projected_step_scalar`` (a tick)."""
    lo, hi, delta, eps0, gamma = -40.0, 40.0, 5.0, 0.002, 3e5
    for theta_s in (-44.0, -40.5, 0.0, 12.0, 41.0, 44.9):
        for _ in range(10):
            s = RNG.normal(size=6) * 10.0 ** RNG.integers(-5, 1)
            expected = project_scalar(theta_s, gamma * float(s @ np.tanh(s / eps0)), lo, hi, delta)
            rates = robust_kernels.robust_pass(theta_s, s, eps0, gamma, lo, hi, delta, 0.0)
            assert np.max(np.abs(rates[:-1] - robust_torque(theta_s, s, eps0))) < TOL
            assert abs(rates[-1] - expected) <= TOL * max(1.0, abs(expected)), (rates[-1], expected)
            tick = robust_kernels.robust_pass(theta_s, s, eps0, gamma, lo, hi, delta, 1e-3)
            assert np.array_equal(tick[:-1], rates[:-1])
            assert abs(tick[-1] - projected_step_scalar(theta_s, expected, 1e-3, lo, hi, delta)) <= TOL * max(1.0, abs(expected))


@pytest.mark.parametrize("basis", [paper_basis(2), PerJointBasis(3, home=[0.1, -0.2, 0.3]),
                                   AdditiveBasis(3, home=[0.1, -0.2, 0.3])], ids=["grid", "per-joint", "additive"])
def test_the_law_in_one_call_is_the_basis_then_the_law_to_the_last_bit(basis):
    compiled = kernels.CompiledBasis(basis)
    n = basis.n if hasattr(basis, "n") else 2
    lo, hi, delta = -2.0, 2.0, 0.5
    for x in _inputs(basis.num_inputs):
        theta = RNG.uniform(lo - delta, hi + delta, n * basis.num_rules)
        s, gamma = RNG.normal(size=n), RNG.uniform(1e3, 1e6, n)
        xi = compiled(x)
        np.testing.assert_array_equal(compiled.law(x, theta, s, gamma, lo, hi, delta, 0.0),
                                      kernels.fuzzy_rates(theta, s, gamma, xi, lo, hi, delta))
        np.testing.assert_array_equal(compiled.law(x, theta, s, gamma, lo, hi, delta, 1e-3),
                                      kernels.fuzzy_tick(theta, s, gamma, xi, lo, hi, delta, 1e-3))


@pytest.mark.parametrize("basis", [paper_basis(2), paper_basis(3), PerJointBasis(3, home=[0.1, -0.2, 0.3]),
                                   AdditiveBasis(3, home=[0.1, -0.2, 0.3])],
                         ids=["grid-4-inputs", "grid-6-inputs", "per-joint", "additive"])
def test_the_flat_kernels_the_systems_call_equal_the_previous_fused_kernels_to_the_last_bit(basis):
    """``fuzzy_pass`` (one kernel for every layout, no lists) against ``grid_fuzzy_pass`` / ``per_joint_fuzzy_pass``:
    the same operations in the same order."""
    compiled = kernels.CompiledBasis(basis)
    n = basis.n if hasattr(basis, "n") else basis.num_inputs // 2
    lo, hi, delta = -2.0, 2.0, 0.5
    geometry = compiled._args[:5]
    for x in _inputs(basis.num_inputs, count=10):
        theta = RNG.uniform(lo - delta, hi + delta, n * basis.num_rules)
        s, gamma = RNG.normal(size=n), RNG.uniform(1e3, 1e6, n)
        for h in (0.0, 1e-3):
            if compiled.layout == kernels.GRID:
                before = kernels.grid_fuzzy_pass(x, *geometry, theta, s, gamma, lo, hi, delta, h)
            else:
                before = kernels.per_joint_fuzzy_pass(x, *geometry, n, compiled.additive, theta, s, gamma, lo, hi,
                                                      delta, h)
            np.testing.assert_array_equal(compiled.law(x, theta, s, gamma, lo, hi, delta, h), before)
