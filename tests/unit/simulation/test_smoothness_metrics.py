"""The torque's smoothness metrics against closed forms: the chatter share of sines, the rate of a ramp, the total
variation of a square wave."""

import math

import numpy as np
import pytest

from afofc_drake.simulation.metrics import (
    chatter_share,
    max_torque_rate,
    smoothness_metrics,
    torque_rate_quantile,
    total_variation_per_s,
)

H = 0.001  # [s] the tick
T = np.arange(0, 2.0, H)  # 2 s: a whole number of periods of every sine below, so no leakage between bins


def _column(x):
    return np.asarray(x, dtype=float).reshape(-1, 1)


def test_a_slow_sine_has_no_share_above_the_cutoff_and_a_fast_one_all_of_it():
    slow = 3.0 + 2.0 * np.sin(2 * np.pi * 5 * T)  # the mean is removed first
    fast = 2.0 * np.sin(2 * np.pi * 100 * T)
    share = chatter_share(np.column_stack([slow, fast]), H, 20.0)
    assert share[0] == pytest.approx(0.0, abs=1e-12)
    assert share[1] == pytest.approx(1.0, abs=1e-12)


def test_a_mix_of_known_amplitudes_splits_its_power_as_their_squares():
    a, b = 3.0, 0.5
    mix = a * np.sin(2 * np.pi * 2 * T) + b * np.cos(2 * np.pi * 150 * T)
    assert chatter_share(_column(mix), H, 20.0)[0] == pytest.approx(b**2 / (a**2 + b**2), rel=1e-9)
    # The cut-off decides: at 200 Hz neither sine is above it.
    assert chatter_share(_column(mix), H, 200.0)[0] == pytest.approx(0.0, abs=1e-12)


def test_a_constant_torque_has_share_zero_and_an_empty_window_nan():
    assert chatter_share(np.full((500, 2), 7.3), H, 20.0) == [0.0, 0.0]
    assert all(math.isnan(v) for v in chatter_share(np.zeros((0, 3)), H, 20.0))
    # Sampled at 10 ms, nothing above 50 Hz can be seen: a share above 60 Hz is no figure.
    assert math.isnan(chatter_share(_column(np.sin(T[::10])), 0.01, 60.0)[0])


def test_the_rate_of_a_ramp_is_its_slope():
    slope = 250.0  # [N m/s]
    ramp = np.column_stack([slope * T, -2 * slope * T])
    assert max_torque_rate(ramp, H) == pytest.approx([slope, 2 * slope], rel=1e-9)
    assert total_variation_per_s(ramp, H) == pytest.approx([slope, 2 * slope], rel=1e-9)


def test_the_total_variation_of_a_square_wave_is_two_jumps_a_period():
    amplitude = 4.0  # [N m]
    i = np.arange(2001)  # 2 s at the tick; a 10 Hz square (100 ticks a period) jumping at i = 25, 75, ..., 1975
    square = amplitude * np.where((i + 25) // 50 % 2 == 0, 1.0, -1.0)
    # 40 jumps of 2 x amplitude in 2 s
    assert total_variation_per_s(_column(square), H)[0] == pytest.approx(40 * 2 * amplitude / 2.0, rel=1e-12)
    assert max_torque_rate(_column(square), H)[0] == pytest.approx(2 * amplitude / H, rel=1e-12)


def test_smoothness_reads_the_steady_window_and_warns_per_joint():
    t = np.arange(0, 4.0, H)
    calm = np.sin(2 * np.pi * 1 * t)
    # Joint 2 chatters in the steady window only (t >= 2 s): a 100 Hz square of 1 N m on a 1 Hz sine.
    chattering = calm + np.where(t >= 2, np.sign(np.sin(2 * np.pi * 100 * (t + H / 2))), 0.0)
    m, warnings = smoothness_metrics(t, np.column_stack([calm, chattering]), H, 2.0, 20.0, 0.05, [np.inf] * 2, 0.99)
    assert m.chatter_share[0] == pytest.approx(0.0, abs=1e-12)
    assert m.chatter_share[1] > 0.5
    assert m.torque_sample_period == H
    assert len(warnings) == 1 and warnings[0].startswith("joint 2 chatters")
    _, before = smoothness_metrics(t, np.column_stack([calm, chattering]), H, 0.0, 20.0, 1.0, [np.inf] * 2, 0.99)
    assert before == []  # warn_share 1: never


def test_the_whole_run_sees_a_start_that_the_steady_window_does_not():
    t = np.arange(0, 4.0, H)
    calm = np.sin(2 * np.pi * 1 * t)
    # Joint 2 chatters in its first second only: a 100 Hz square of 1 N m, whose every jump is 2 N m in one tick.
    start = calm + np.where(t < 1, np.sign(np.sin(2 * np.pi * 100 * (t + H / 2))), 0.0)
    m, warnings = smoothness_metrics(t, np.column_stack([calm, start]), H, 2.0, 20.0, 0.05, [1e3, 1e3], 0.99)
    assert m.chatter_share[1] == pytest.approx(0.0, abs=1e-12)  # the steady window is calm
    assert m.run_chatter_share[0] == pytest.approx(0.0, abs=1e-12)
    assert m.run_chatter_share[1] > 0.3  # the square's power (1 N m^2 over 1 s) against the sine's (0.5 over 4 s)
    # 200 jumps of 2 N m in 4000 ticks: 5 % of the ticks at 2000 N m/s, so the 99th percentile is a jump
    assert m.run_torque_rate[1] == pytest.approx(2.0 / H, rel=1e-2)
    # the calm joint's largest rate is the 1 Hz sine's slope, 2 pi N m/s: under it at every tick
    assert m.run_torque_rate[0] <= 2 * np.pi * 1.0 + 1e-9
    assert [w.split(":")[0] for w in warnings] == ["joint 2 chatters over the run", "joint 2's torque rate passes its limit"]


def test_rate_quantile_is_the_share_of_ticks_within_it():
    steps = np.concatenate([np.zeros(1), np.cumsum(np.r_[np.full(98, 1.0), np.full(2, 5.0)])])
    # 98 steps of 1 and 2 of 5 (per tick): 98 % of the ticks within 1 / H
    assert torque_rate_quantile(_column(steps), H, 0.98)[0] == pytest.approx(1.0 / H, rel=1e-12)
    assert torque_rate_quantile(_column(steps), H, 1.0)[0] == pytest.approx(5.0 / H, rel=1e-12)
