"""The fused kernel against the two kernels whose code it repeats and the unfused loop's C++ blocks, to the last bit, at
random inputs (six inputs on the full grid: an odd factor carried in the pairing)."""

import numpy as np
import pytest
from numba import njit
from pydrake.systems.primitives import MatrixGain

from afofc_drake.laws import controller_kernel, kernel_cache, kernels, robust_kernels
from afofc_drake.laws.fuzzy import make_rule_base

RNG = np.random.default_rng(23)


def _matrix_gain(K, u):
    """K u as Drake's MatrixGain computes it (the unfused loop's ``joint_scale``)."""
    gain = MatrixGain(K)
    context = gain.CreateDefaultContext()
    gain.get_input_port().FixValue(context, u)
    return gain.get_output_port().Eval(context)


@pytest.mark.parametrize("rule_base,n", [("full", 2), ("full", 3), ("per_joint", 6), ("additive", 3)])
@pytest.mark.parametrize("h", [0.0, 0.001])
@pytest.mark.parametrize("scaled", [False, True])
def test_the_fused_pass_is_the_two_laws_then_budget_sum_saturation_and_scale(rule_base, n, h, scaled):
    kernel_cache.load()
    basis = make_rule_base(rule_base, n, np.zeros(n))
    args = kernels.CompiledBasis(basis).arguments
    R = basis.num_rules
    for trial in range(20):
        x = RNG.uniform(-3, 3, basis.num_inputs) * (1e3 if trial % 5 == 4 else 1.0)  # its q part is used
        theta = RNG.uniform(-11, 11, R * n)  # inside and just outside the box: the projection acts
        s = RNG.normal(0, 2, n)
        gamma = RNG.uniform(100, 1e4, n)
        theta_s = np.array([RNG.uniform(-10.5, 10.5)])
        b = np.where(RNG.random(n) < 0.5, 1.0, RNG.uniform(1, 3, n))
        limit = RNG.uniform(0.5, 20, n)  # low enough that some joints saturate
        K = RNG.normal(0, 1, (n, n)) + 3 * np.eye(n) if scaled else np.eye(n)
        e, q, x_desired = RNG.normal(0, 1, 2 * n), x[:n], RNG.normal(0, 1, 2 * n)
        Z, I = np.zeros((n, n)), np.eye(n)  # q_d' - e2 from (q_d, q_d', e1, e2), as the unfused fuzzy_input forms it
        x = np.concatenate([q, _matrix_gain(np.hstack([Z, I, Z, -I]), np.concatenate([x_desired, e]))])
        S = RNG.normal(0, 1, (n, 2 * n))
        s = _matrix_gain(S, e)  # the unfused sliding_gain
        fused = np.full(5 * n + theta.size + 1, np.nan)  # every entry written: none is left NaN
        controller_kernel.controller_pass(fused, e, q, x_desired, theta, theta_s, S, *args, gamma, -10.0, 10.0, 0.1,
                                          h, 0.01, 500.0, -10.0, 10.0, 0.1, b, limit, K, scaled)
        fuzzy = kernels.fuzzy_pass(x, *args, theta, s, gamma, -10.0, 10.0, 0.1, h)
        robust = robust_kernels.robust_pass(float(theta_s[0]), s, 0.01, 500.0, -10.0, 10.0, 0.1, h)
        u = np.clip(b * fuzzy[:n] + robust[:n], -limit, limit)
        tau = _matrix_gain(K, u) if scaled else u
        expected = np.concatenate([tau, fuzzy[:n], robust[:n], x, fuzzy[n:], robust[n:]])
        np.testing.assert_array_equal(fused, expected)


def test_a_kernel_loaded_from_the_cache_without_numbas_set_up_is_the_compiled_one():
    """``kernel_cache._load_cached`` into a new dispatcher of ``controller_pass`` (the same function, so the same cache
    entry): found for the types the systems pass and equal to the last bit; a miss for types never compiled."""
    kernel_cache.load()  # in the cache now, loaded or compiled
    kernel, args = controller_kernel.warm_call()
    fresh = njit(cache=True)(kernel.py_func)
    assert kernel_cache._load_cached(fresh, args)
    assert sum(fresh.stats.cache_hits.values()) == 1 and len(fresh.signatures) == 1
    basis = make_rule_base("per_joint", 3, np.zeros(3))
    e, q, x_desired = RNG.normal(0, 1, 6), RNG.uniform(-3, 3, 3), RNG.normal(0, 1, 6)
    call = (e, q, x_desired, RNG.uniform(-11, 11, 75), np.array([2.0]), RNG.normal(0, 1, (3, 6)),
            *kernels.CompiledBasis(basis).arguments, np.full(3, 500.0), -10.0, 10.0, 0.1, 0.001, 0.01, 500.0, -10.0,
            10.0, 0.1, np.full(3, 1.5), np.full(3, 5.0), np.eye(3), True)
    loaded, compiled = np.full(91, np.nan), np.full(91, np.nan)
    fresh(loaded, *call)
    kernel(compiled, *call)
    np.testing.assert_array_equal(loaded, compiled)
    assert len(fresh.signatures) == 1  # the call ran the loaded code: nothing compiled
    other = njit(cache=True)(kernel.py_func)
    assert not kernel_cache._load_cached(other, tuple(np.float32(a) if isinstance(a, float) else a for a in args))
