"""The oracle of ``laws.driver_kernel``: the driver's arithmetic as the package had it before the chain's five blocks
(the lost-command policy, the expiry, a LinearSystem low-pass, the rate limit, the guard) were folded into one compiled
pass, each behaviour a numpy function, and ``WrittenOutChain`` composing them tick by tick as those blocks did.
What libfranka, drake-franka-driver and drake-iiwa-driver do to a torque command, per tick h:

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


class WrittenOutChain:
    """The five blocks' states and their order at a tick, in numpy: ``tick`` returns the torque and advances."""

    def __init__(self, *, num_joints: int, period: float, lost_command_limit: int, watchdog_age: float,
                 command_expiry: float, damping: float, low_pass_cutoff: float, torque_rate_limit: float,
                 count_after: float, loss: np.ndarray):
        n = num_joints
        self.period, self.limit, self.watchdog_age, self.expiry = period, lost_command_limit, watchdog_age, \
            command_expiry
        self.damping, self.max_step, self.count_after, self.loss = damping, torque_rate_limit * period, count_after, \
            loss
        self.low_pass = low_pass_matrices(low_pass_cutoff, n, period) if low_pass_cutoff > 0 else None
        self.command, self.y, self.last = np.zeros(n), np.zeros(n), np.zeros(n)
        self.k = self.age = 0
        self.latch = False
        self.counts = {name: 0 for name in ("reused", "stopped", "expired", "acted", "late", "braked", "dropped")}

    def tick(self, command, arrived: bool, velocity, fault: bool, gravity) -> np.ndarray:
        c = self.counts
        dropped = bool(self.loss[min(self.k, self.loss.size - 1)])
        fresh = arrived and not dropped
        age = command_age(fresh, self.age)
        used = np.array(command, dtype=float) if fresh else self.command
        stop = self.latch or stopped(age, self.period, self.limit, self.watchdog_age)
        tau = used
        if expired(age, self.period, self.expiry):
            tau = damping_torque(velocity, self.damping)
            c["expired"] += 1
        if self.low_pass is not None:
            _, _, C, D = self.low_pass  # y = C x + D u; the state's A x + B u is the same y
            tau = C @ self.y + D @ tau
            self.y = tau
        if np.isfinite(self.max_step):
            limited = rate_limited(tau, self.last, self.max_step)
            acted = bool(np.any(limited != tau))
            c["acted"] += acted
            c["late"] += acted and self.k * self.period >= self.count_after - 1e-12
            tau = self.last = limited
        braking = fault or stop
        if braking:
            tau = damping_torque(velocity, self.damping)
        c["reused"] += not fresh
        c["stopped"] += stop
        c["braked"] += braking
        c["dropped"] += dropped
        self.command, self.age, self.latch, self.k = used, age, stop, self.k + 1
        return tau + gravity
