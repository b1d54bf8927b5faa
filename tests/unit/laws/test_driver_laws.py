"""The driver's arithmetic (laws.driver), with closed-form answers."""

import math

import numpy as np

from afofc_drake.laws.driver import (
    command_age,
    command_loss_mask,
    damping_torque,
    expired,
    low_pass_gain,
    low_pass_matrices,
    rate_limited,
    stopped,
)


def test_the_rate_limit_moves_at_most_its_step_and_keeps_a_command_within_it_bit_for_bit():
    previous = np.array([0.0, 0.0, 1.0])
    command = np.array([0.3, -5.0, 1.0 + 0.1])
    out = rate_limited(command, previous, 1.0)
    np.testing.assert_array_equal(out, [0.3, -1.0, 1.1])
    assert out[2] == command[2]  # within the step: the command's own bits


def test_libfrankas_low_pass_gain_at_100_hz_and_1_khz():
    g = low_pass_gain(100.0, 0.001)
    assert math.isclose(g, 0.001 / (0.001 + 1 / (200 * math.pi)), rel_tol=1e-15)
    assert math.isclose(g, 0.38586954509503757, rel_tol=1e-12)
    A, B, C, D = low_pass_matrices(100.0, 2, 0.001)
    np.testing.assert_allclose(A, (1 - g) * np.eye(2), rtol=0, atol=0)
    np.testing.assert_allclose(D, g * np.eye(2), rtol=0, atol=0)
    np.testing.assert_array_equal(A, C)
    np.testing.assert_array_equal(B, D)


def test_the_age_counts_ticks_since_the_last_fresh_command():
    age = 0
    ages = []
    for fresh in (True, False, False, True, False):
        age = command_age(fresh, age)
        ages.append(age)
    assert ages == [0, 1, 2, 0, 1]


def test_the_stop_after_n_lost_in_a_row_and_the_watchdog():
    assert not stopped(19, 0.001, 20, 0.0) and stopped(20, 0.001, 20, 0.0)  # libfranka: the 20th lost stops
    assert not stopped(1000, 0.001, 0, 0.0)  # neither: never
    assert not stopped(10, 0.001, 0, 0.01) and stopped(11, 0.001, 0, 0.01)  # 10 ms is not older than 10 ms


def test_expiry_after_its_age_and_never_at_zero():
    assert not expired(100, 0.001, 0.1) and expired(101, 0.001, 0.1)
    assert not expired(10 ** 6, 0.001, 0.0)
    np.testing.assert_array_equal(damping_torque(np.array([1.0, -2.0]), 10.0), [-10.0, 20.0])


def test_the_loss_mask_is_seeded_and_near_its_share():
    a = command_loss_mask(0.1, 3, 20000)
    np.testing.assert_array_equal(a, command_loss_mask(0.1, 3, 20000))
    assert not np.array_equal(a, command_loss_mask(0.1, 4, 20000))
    assert abs(a.mean() - 0.1) < 0.01  # 20000 Bernoulli(0.1): sd 0.002
    assert not command_loss_mask(0.0, 3, 100).any()
