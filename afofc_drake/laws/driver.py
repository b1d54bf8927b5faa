"""The arm driver's arithmetic, Drake-free (``systems/driver_*.py`` wire it to ports; ``diagrams/drivers/chain.py``
composes them). What libfranka, drake-franka-driver and drake-iiwa-driver do to a torque command, per tick h:

    lost command   a tick without a fresh command reuses the last one; age a = ticks since the last fresh one
    stop           a >= lost_command_limit (libfranka: 20), or a h > watchdog_age: a latched fault (the brake)
    expiry         a h > command_expiry (drake-franka-driver 0.1 s, drake-iiwa-driver 0.05 s): tau = -D q'
    low-pass       y[k] = g u[k] + (1 - g) y[k-1],  g = h / (h + 1 / (2 pi f_c))   (libfranka's lowpassFilter)
    rate limit     |y[k] - y[k-1]| <= r h per joint                                  (libfranka's limitRate)
"""

from __future__ import annotations

import math

import numpy as np


def rate_limited(command: np.ndarray, previous: np.ndarray, max_step: float) -> np.ndarray:
    """``command``, or ``previous`` moved toward it by at most ``max_step`` [N m] per joint: a joint within the
    limit keeps its command's own bits (no previous + (command - previous) rounding)."""
    step = command - previous
    return np.where(np.abs(step) <= max_step, command, previous + np.clip(step, -max_step, max_step))


def low_pass_gain(cutoff: float, period: float) -> float:
    """libfranka's first-order low-pass gain g (the weight of the new sample): h / (h + 1 / (2 pi f_c)), for a
    cut-off ``cutoff`` [Hz] > 0 at the tick ``period`` [s]."""
    return period / (period + 1.0 / (2.0 * math.pi * cutoff))


def low_pass_matrices(cutoff: float, num_joints: int, period: float):
    """(A, B, C, D) of the filter as a discrete LinearSystem with state y[k-1]: the tick's own sample passes at
    once (y[k] = C x + D u, a direct feedthrough), A = C = (1 - g) I, B = D = g I."""
    g = low_pass_gain(cutoff, period)
    eye = np.eye(num_joints)
    return (1 - g) * eye, g * eye, (1 - g) * eye, g * eye


def command_age(fresh: bool, previous_age: int) -> int:
    """[ticks] the command's age at this tick: 0 with a fresh command, else one more than at the last tick."""
    return 0 if fresh else previous_age + 1


def stopped(age: int, period: float, lost_command_limit: int, watchdog_age: float) -> bool:
    """Whether a command ``age`` ticks old stops the arm: ``lost_command_limit`` > 0 lost in a row (libfranka's
    communication_constraints_violation), or older than ``watchdog_age`` [s] (> 0; 0: no watchdog)."""
    lost = lost_command_limit > 0 and age >= lost_command_limit
    late = watchdog_age > 0 and age * period > watchdog_age * (1 + 1e-9)
    return bool(lost or late)


def expired(age: int, period: float, command_expiry: float) -> bool:
    """Whether a command ``age`` ticks old has expired (older than ``command_expiry`` [s] > 0; 0: never)."""
    return bool(command_expiry > 0 and age * period > command_expiry * (1 + 1e-9))


def damping_torque(velocity: np.ndarray, damping: float) -> np.ndarray:
    """[N m] -D q': the brake's, and the expiry's fallback (gravity compensation is added after)."""
    return -damping * np.asarray(velocity)


def command_loss_mask(share: float, seed: int, num_ticks: int) -> np.ndarray:
    """(num_ticks) bool: the ticks whose command is lost, each independently with probability ``share``, from
    ``seed`` (the same ticks in process and in the arm)."""
    if share <= 0:
        return np.zeros(num_ticks, dtype=bool)
    return np.random.default_rng(seed).random(num_ticks) < share
