"""The composed fused pass against the kernel it was written out as (``written_out_kernel``, the oracle) and against
its parts as the unfused blocks call them with the unfused loop's C++ blocks around them, to the last bit, at random
inputs (six inputs on the full grid: an odd factor carried in the pairing)."""

import numpy as np
import pytest
import written_out_kernel
from numba import njit
from pydrake.systems.primitives import MatrixGain

from afofc_drake.laws import controller_kernel, kernel_cache, kernel_records
from afofc_drake.laws.fuzzy import make_rule_base
from afofc_drake.laws.kernel_records import (
    assembly_record,
    basis_record,
    controller_record,
    law_record,
    robust_record,
    workspace,
)

RNG = np.random.default_rng(23)
CASES = [("full", 2), ("full", 3), ("per_joint", 6), ("additive", 3)]


def _matrix_gain(K, u):
    """K u as Drake's MatrixGain computes it (the unfused loop's ``sliding_gain``, ``fuzzy_input``, ``joint_scale``)."""
    gain = MatrixGain(K)
    context = gain.CreateDefaultContext()
    gain.get_input_port().FixValue(context, u)
    return gain.get_output_port().Eval(context)


def _random_call(basis, n, h, scaled, trial):
    """(signals, the records' values) at random: inside and just outside the boxes, far outside every set 1 in 5."""
    R = basis.num_rules
    q = RNG.uniform(-3, 3, n) * (1e3 if trial % 5 == 4 else 1.0)
    signals = (RNG.normal(0, 1, 2 * n), q, RNG.normal(0, 1, 2 * n), RNG.uniform(-11, 11, R * n),
               np.array([RNG.uniform(-10.5, 10.5)]))
    values = {"S": RNG.normal(0, 1, (n, 2 * n)), "gamma": RNG.uniform(100, 1e4, n),
              "b": np.where(RNG.random(n) < 0.5, 1.0, RNG.uniform(1, 3, n)),
              "limit": RNG.uniform(0.5, 20, n),  # low enough that some joints saturate
              "K": RNG.normal(0, 1, (n, n)) + 3 * np.eye(n) if scaled else None, "h": h}
    return signals, values


def _records(basis, v):
    law = law_record(v["gamma"], -10.0, 10.0, 0.1, v["h"])
    robust = robust_record(0.01, 500.0, -10.0, 10.0, 0.1, v["h"])
    return controller_record(basis, law, robust, assembly_record(v["S"], v["b"], v["limit"], v["K"]))


@pytest.mark.parametrize("rule_base,n", CASES)
@pytest.mark.parametrize("h", [0.0, 0.001])
@pytest.mark.parametrize("scaled", [False, True])
def test_the_composed_pass_is_the_written_out_kernel_to_the_last_bit(rule_base, n, h, scaled):
    kernel_cache.load()
    basis = make_rule_base(rule_base, n, np.zeros(n))
    old_basis = tuple(basis_record(basis))
    for trial in range(20):
        signals, v = _random_call(basis, n, h, scaled, trial)
        controller = _records(basis, v)
        composed = np.full(5 * n + signals[3].size + 1, np.nan)  # every entry written: none is left NaN
        controller_kernel.controller_pass(composed, *signals, controller, workspace(controller.basis, n))
        written_out = np.full_like(composed, np.nan)
        K = np.eye(n) if v["K"] is None else v["K"]
        written_out_kernel.controller_pass(written_out, *signals, v["S"], *old_basis, v["gamma"], -10.0, 10.0, 0.1,
                                           h, 0.01, 500.0, -10.0, 10.0, 0.1, v["b"], v["limit"], K, scaled)
        np.testing.assert_array_equal(composed, written_out)


@pytest.mark.parametrize("rule_base,n", CASES)
@pytest.mark.parametrize("h", [0.0, 0.001])
@pytest.mark.parametrize("scaled", [False, True])
def test_the_fused_pass_is_the_two_laws_then_budget_sum_saturation_and_scale(rule_base, n, h, scaled):
    kernel_cache.load()
    basis = make_rule_base(rule_base, n, np.zeros(n))
    for trial in range(20):
        (e, q, x_desired, theta, theta_s), v = _random_call(basis, n, h, scaled, trial)
        controller = _records(basis, v)
        fused = np.full(5 * n + theta.size + 1, np.nan)
        controller_kernel.controller_pass(fused, e, q, x_desired, theta, theta_s, controller,
                                          workspace(controller.basis, n))
        Z, I = np.zeros((n, n)), np.eye(n)  # q_d' - e2 from (q_d, q_d', e1, e2), as the unfused fuzzy_input forms it
        x = np.concatenate([q, _matrix_gain(np.hstack([Z, I, Z, -I]), np.concatenate([x_desired, e]))])
        s = _matrix_gain(v["S"], e)  # the unfused sliding_gain
        fuzzy, robust = np.empty(n + theta.size), np.empty(n + 1)
        controller_kernel.fuzzy_pass(fuzzy, x, theta, s, controller.basis, controller.law,
                                     workspace(controller.basis, n))
        controller_kernel.robust_pass(robust, float(theta_s[0]), s, controller.robust)
        u = np.clip(v["b"] * fuzzy[:n] + robust[:n], -v["limit"], v["limit"])
        tau = u if v["K"] is None else _matrix_gain(v["K"], u)
        np.testing.assert_array_equal(fused, np.concatenate([tau, fuzzy[:n], robust[:n], x, fuzzy[n:], robust[n:]]))


def test_a_kernel_loaded_from_the_cache_without_numbas_set_up_is_the_compiled_one():
    """``kernel_cache._load_cached`` into a new dispatcher of ``controller_pass`` (the same function, so the same cache
    entry): found for the types the systems pass and equal to the last bit; a miss for types never compiled."""
    kernel_cache.load()  # in the cache now, loaded or compiled
    kernel, args = kernel_cache.warm_call(controller_kernel.controller_pass)
    fresh = njit(cache=True)(kernel.py_func)
    assert kernel_cache._load_cached(fresh, args)
    assert sum(fresh.stats.cache_hits.values()) == 1 and len(fresh.signatures) == 1
    basis = make_rule_base("per_joint", 3, np.zeros(3))
    signals, v = _random_call(basis, 3, 0.001, True, 0)
    controller = _records(basis, v)
    loaded, compiled = np.full(91, np.nan), np.full(91, np.nan)
    fresh(loaded, *signals, controller, workspace(controller.basis, 3))
    kernel(compiled, *signals, controller, workspace(controller.basis, 3))
    np.testing.assert_array_equal(loaded, compiled)
    assert len(fresh.signatures) == 1  # the call ran the loaded code: nothing compiled
    other = njit(cache=True)(kernel.py_func)
    assert not kernel_cache._load_cached(other, (args[0].astype(np.float32), *args[1:]))


def _observer_step(A, B, C, D, z, e1):
    """(e_hat, z_next) as Drake's discrete LinearSystem (the loop's ``observer.eq13``) computes them: its output and
    its update from the state z with the input e1."""
    from pydrake.systems.primitives import LinearSystem

    system = LinearSystem(A, B, C, D, time_period=0.001)
    context = system.CreateDefaultContext()
    context.SetDiscreteState(z)
    system.get_input_port().FixValue(context, e1)
    return (system.get_output_port().Eval(context).copy(),
            system.EvalUniquePeriodicDiscreteUpdate(context).get_vector().CopyToVector())


@pytest.mark.parametrize("rule_base,n", CASES)
@pytest.mark.parametrize("scaled", [False, True])
def test_the_observed_pass_is_the_observers_linear_system_then_the_fused_pass(rule_base, n, scaled):
    """``observed_pass`` as ``ObservedControllerLaw`` calls it (q, x_desired and the held output in one vector), against
    the blocks it
    fold: e1 = q_d - q (``position_error``, a MatrixGain), the observer's LinearSystem (its output e_hat and its
    update, dense A, B, C, D so that every product sums many terms: a full H1, H2 or the Tustin form), then
    ``controller_pass`` reading e_hat and the held Theta, theta_s: to the last bit."""
    kernel_cache.load()
    basis = make_rule_base(rule_base, n, np.zeros(n))
    for trial in range(10):
        (_, q, x_desired, theta, theta_s), v = _random_call(basis, n, 0.001, scaled, trial)
        controller = _records(basis, v)
        A, C = RNG.normal(0, 0.5, (2 * n, 2 * n)), RNG.normal(0, 0.5, (2 * n, 2 * n))
        B, D = RNG.normal(0, 50, (2 * n, n)), RNG.normal(0, 50, (2 * n, n))
        z = RNG.normal(0, 1, 2 * n)
        held = np.concatenate([RNG.normal(0, 1, 5 * n), theta, theta_s, RNG.normal(0, 1, 2 * n), z])  # last tick's
        observed = np.full(9 * n + theta.size + 1, np.nan)  # every entry written: none is left NaN
        controller_kernel.observed_pass(observed, np.concatenate([q, x_desired, held]),
                                        kernel_records.observer_record(A, B, C, D), controller,
                                        workspace(controller.basis, n))  # as ObservedControllerLaw
        I, Z = np.eye(n), np.zeros((n, n))
        e1 = _matrix_gain(np.hstack([I, Z, -I]), np.concatenate([x_desired, q]))
        e_hat, z_next = _observer_step(A, B, C, D, z, e1)
        fused = np.full(5 * n + theta.size + 1, np.nan)
        controller_kernel.controller_pass(fused, e_hat, q, x_desired, theta, theta_s, controller,
                                          workspace(controller.basis, n))
        np.testing.assert_array_equal(observed, np.concatenate([fused, e_hat, z_next]))
