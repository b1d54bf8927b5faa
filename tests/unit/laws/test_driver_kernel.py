"""The driver's compiled tick (laws.driver_kernel), Drake-free: each behaviour made to act with its closed-form answer,
then the whole pass against the written-out oracle (the five blocks it replaced) on random ticks, to the last bit."""

import math

import numpy as np
import pytest
from written_out_driver import WrittenOutChain

from afofc_drake.laws import driver_kernel as dk
from afofc_drake.laws.driver_kernel import (
    DriverLawSettings,
    command_loss_mask,
    driver_law,
    driver_pass,
    low_pass_gain,
    memory_size,
)

H = 0.001


def _ticks(law, commands, arrived=None, velocity=None, fault=None, gravity=None):
    """The pass run tick after tick, its output held as the chain's ZeroOrderHold holds it: (outputs (ticks x size),
    the last memory)."""
    commands = np.atleast_2d(np.asarray(commands, dtype=float))
    ticks, n = commands.shape
    held = np.zeros(n + memory_size(n))
    outs = []
    for k in range(ticks):
        out = np.zeros_like(held)
        driver_pass(out, held, commands[k], np.array([1.0 if arrived is None else float(arrived[k])]),
                    np.concatenate([np.zeros(n), np.zeros(n) if velocity is None else velocity]),
                    np.array([0.0 if fault is None else float(fault[k])]),
                    np.zeros(n) if gravity is None else np.asarray(gravity, dtype=float), law)
        outs.append(out)
        held = out
    return np.array(outs), held


def _count(held, n, index) -> int:
    return int(held[4 * n + index])


def test_the_rate_limit_ramps_a_step_at_its_limit_and_counts_the_ticks_it_acted():
    law = driver_law(DriverLawSettings(torque_rate_limit=1000.0, count_after=0.005), period=H)
    out, held = _ticks(law, [[10.0, 0.5]] * 20)
    np.testing.assert_array_equal(out[:, 0], np.minimum(10.0, np.arange(1, 21, dtype=float)))  # 1 N m a tick
    np.testing.assert_array_equal(out[:, 1], 0.5)  # within the step at once, its own bits
    assert (_count(held, 2, dk.ACTED), _count(held, 2, dk.LATE)) == (9, 4)  # ticks 0..8; of them 5..8 at >= 5 ms


def test_a_joint_within_the_rate_limit_keeps_its_commands_own_bits():
    law = driver_law(DriverLawSettings(torque_rate_limit=1000.0), period=H)  # 1 N m a tick
    command = [5.0, 0.3, -3.0, 0.1 + 1e-17 + 0.7]
    out, _ = _ticks(law, [[0.0, 1.0, -1.0, 0.1], command])
    np.testing.assert_array_equal(out[1, :4], [1.0, 0.3, -2.0, command[3]])  # not last + (command - last)


def test_the_low_pass_is_libfrankas_first_order_filter_at_the_tick():
    g = low_pass_gain(100.0, H)
    assert math.isclose(g, 0.38586954509503757, rel_tol=1e-12)  # h / (h + 1 / (2 pi 100 Hz)) at 1 kHz
    out, _ = _ticks(driver_law(DriverLawSettings(low_pass_cutoff=100.0), period=H), [[1.0]] * 10)
    np.testing.assert_allclose(out[:, 0], 1 - (1 - g) ** np.arange(1, 11), rtol=0, atol=1e-15)


def test_a_lost_command_reuses_the_last_and_n_lost_in_a_row_stop_the_arm_with_the_brake():
    law = driver_law(DriverLawSettings(lost_command_limit=3, damping=10.0), period=H)
    fresh = [1, 0, 1, 0, 0, 0, 1, 1]
    velocity = np.array([0.5])
    out, held = _ticks(law, [[k + 1.0] for k in range(8)], arrived=fresh, velocity=velocity)
    n, s = 1, 4
    np.testing.assert_array_equal(out[:, n], [1, 1, 3, 3, 3, 3, 7, 8])  # the command in use
    np.testing.assert_array_equal(out[:, s + dk.AGE], [0, 1, 0, 1, 2, 3, 0, 0])
    np.testing.assert_array_equal(out[:, s + dk.LATCH], [0, 0, 0, 0, 0, 1, 1, 1])  # the 3rd lost in a row; latched
    np.testing.assert_array_equal(out[:, 0], [1, 1, 3, 3, 3, -5, -5, -5])  # then -D q'
    assert [dk.stopped(o, n) for o in out] == [False] * 5 + [True] * 3
    assert (_count(held, n, dk.REUSED), _count(held, n, dk.STOPPED), _count(held, n, dk.BRAKED)) == (4, 3, 3)


def test_the_watchdog_stops_a_command_older_than_its_age():
    law = driver_law(DriverLawSettings(watchdog_age=0.002), period=H)
    out, _ = _ticks(law, [[1.0]] * 5, arrived=[1, 0, 0, 0, 0])
    np.testing.assert_array_equal(out[:, 4 + dk.LATCH], [0, 0, 0, 1, 1])  # 3 ms old > 2 ms


def test_an_expired_command_gives_way_to_damping():
    law = driver_law(DriverLawSettings(command_expiry=0.002, damping=10.0), period=H)
    out, held = _ticks(law, [[5.0, 6.0]] * 5, arrived=[1, 0, 0, 0, 0], velocity=np.array([1.0, -2.0]))
    np.testing.assert_array_equal(out[:, :2], [[5, 6], [5, 6], [5, 6], [-10, 20], [-10, 20]])  # 3 ms > 2 ms
    assert _count(held, 2, dk.EXPIRED) == 2 and _count(held, 2, dk.LATCH) == 0


@pytest.mark.parametrize("behaves", [True, False])
def test_the_guard_brakes_on_a_fault_and_adds_gravity(behaves):
    # behaves False: !Direct in the arm, the guard alone
    law = driver_law(DriverLawSettings(behaves=behaves, damping=10.0), period=H)
    out, held = _ticks(law, [[5.0, 6.0]] * 4, velocity=np.array([1.0, -2.0]), fault=[0, 0, 1, 1],
                       gravity=[0.5, 0.25])
    np.testing.assert_array_equal(out[:, :2], [[5.5, 6.25], [5.5, 6.25], [-9.5, 20.25], [-9.5, 20.25]])
    assert _count(held, 2, dk.BRAKED) == 2


def test_the_injected_loss_drops_the_masked_ticks_as_lost_commands():
    law = driver_law(DriverLawSettings(), period=H, loss=command_loss_mask(0.3, 7, 51))
    out, held = _ticks(law, [[1.0]] * 50)
    mask = command_loss_mask(0.3, 7, 51)[:50]
    np.testing.assert_array_equal(out[:, 4 + dk.AGE] > 0, mask)  # a dropped tick ages the command
    assert 0 < _count(held, 1, dk.DROPPED) == _count(held, 1, dk.REUSED) == int(mask.sum())


def test_the_loss_mask_is_seeded_and_near_its_share():
    a = command_loss_mask(0.1, 3, 20000)
    np.testing.assert_array_equal(a, command_loss_mask(0.1, 3, 20000))
    assert not np.array_equal(a, command_loss_mask(0.1, 4, 20000))
    assert abs(a.mean() - 0.1) < 0.01  # 20000 Bernoulli(0.1): sd 0.002
    assert not command_loss_mask(0.0, 3, 100).any()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_pass_equals_the_five_blocks_it_replaced_to_the_last_bit(seed):
    """Every behaviour on at once (a loss, lost commands reused, expiry, the low-pass, the rate limit, a fault late
    in the run, a stop after lost commands before it), random commands, velocities and gravity: the same torque and
    counts as the written-out chain."""
    rng = np.random.default_rng(seed)
    n, ticks = 3, 600
    settings = {"lost_command_limit": 8, "watchdog_age": 0.0, "command_expiry": 0.003, "damping": 7.5,
                "low_pass_cutoff": 100.0, "torque_rate_limit": 1000.0, "count_after": 0.2}
    law = driver_law(DriverLawSettings(**settings), period=H, loss=command_loss_mask(0.25, seed, ticks + 1))
    oracle = WrittenOutChain(num_joints=n, loss=law.loss, period=H, **settings)
    commands = np.cumsum(rng.normal(0, 1.5, (ticks, n)), axis=0)  # steps above and below 1 N m a tick
    arrived = rng.random(ticks) > 0.05
    arrived[400:410] = False  # 8 lost in a row at the latest: the stop, latched to the end
    velocity = rng.normal(0, 1, (ticks, n))
    gravity = rng.normal(0, 5, (ticks, n))
    fault = np.arange(ticks) >= 550
    held = np.zeros(n + memory_size(n))
    for k in range(ticks):
        out = np.zeros_like(held)
        driver_pass(out, held, commands[k], np.array([float(arrived[k])]), np.concatenate([np.zeros(n), velocity[k]]),
                    np.array([float(fault[k])]), gravity[k], law)
        np.testing.assert_array_equal(out[:n], oracle.tick(commands[k], arrived[k], velocity[k], fault[k], gravity[k]))
        held = out
    counts = {name: _count(held, n, getattr(dk, name.upper())) for name in oracle.counts}
    assert counts == oracle.counts
    assert min(counts.values()) > 0  # every behaviour acted
