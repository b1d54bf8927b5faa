"""The arm driver's tick, compiled with numba: what libfranka, drake-franka-driver and drake-iiwa-driver do to a torque
command, in the order they do it, per tick h (``systems.driver_tick`` wires it to ports, ``diagrams.drivers.chain``
holds its memory in a ``ZeroOrderHold``):

    loss        a seeded share of ticks whose command never arrives (``driver.command_loss``, the same ticks in
                process and in the arm)
    lost        a tick without a fresh command reuses the last one; age a = ticks since the last fresh one; the arm
                stops (latched) once a >= lost_command_limit (libfranka: 20) or a h > watchdog_age
    expiry      a h > command_expiry (drake-franka-driver 0.1 s, drake-iiwa-driver 0.05 s): tau = -D q'
    low-pass    y[k] = (1 - g) y[k-1] + g u[k],  g = h / (h + 1 / (2 pi f_c))   (libfranka's lowpassFilter)
    rate limit  |y[k] - y[k-1]| <= r h per joint                                   (libfranka's limitRate)
    guard       stopped or faulted: tau = -D q' (the brake); then + g(q) with gravity compensation

One pass a tick reads the memory the hold kept from the last tick and writes this tick's torque and the next memory.
A file of its own: numba's cache is keyed by the source file, so no other kernel's cache goes stale when this
changes. Each part is written as the blocks it replaced computed it, to the last bit (the low-pass as Drake's
``LinearSystem`` sums C x + D u on a diagonal; a joint within the rate limit keeps its command's own bits).
"""

import dataclasses
import math
from typing import NamedTuple

import numpy as np
from numba import njit

_top = njit(cache=True, error_model="numpy")
_part = njit(no_cpython_wrapper=True, no_cfunc_wrapper=True, error_model="numpy")

# The memory after the torque (n) in the pass's output and in the held vector: the command in use (n), the low-pass'
# last output (n), the rate limit's last output (n), then the scalars below (each a count of ticks but AGE).
TICK, AGE, REUSED, LATCH, STOPPED, EXPIRED, ACTED, LATE, BRAKED, DROPPED = range(10)
SCALARS = 10


class DriverLaw(NamedTuple):
    """The driver's settings at the tick, as the pass reads them (``driver_law`` builds one)."""

    period: float  # [s] the tick h
    behaves: bool  # False: the guard alone (``!Direct`` in the arm: the watchdog's brake)
    lost_command_limit: int  # [ticks] stop after this many in a row without a command (0: never)
    watchdog_age: float  # [s] stop on a command older than this (0: never)
    command_expiry: float  # [s] a command older than this gives way to damping (0: never)
    damping: float  # [N m s/rad] the brake's and the expiry's D
    gain: float  # [-] the low-pass' g (0: no low-pass)
    keep: float  # [-] 1 - g, as the LinearSystem's matrices hold it
    max_step: float  # [N m] the rate limit r h (inf: none)
    count_after: float  # [s] the rate limit's late count starts at this time (the start transient left out)
    loss: np.ndarray  # (ticks) bool: the ticks whose command is lost (``command_loss_mask``; all False: none)


def memory_size(num_joints: int) -> int:
    """The memory's entries after the torque: three vectors of n, and the scalars."""
    return 3 * num_joints + SCALARS


def command_loss_mask(share: float, seed: int, num_ticks: int) -> np.ndarray:
    """(num_ticks) bool: the ticks whose command is lost, each independently with probability ``share``, from
    ``seed`` (the same ticks in process and in the arm)."""
    if share <= 0:
        return np.zeros(num_ticks, dtype=np.bool_)
    return np.random.default_rng(seed).random(num_ticks) < share


def low_pass_gain(cutoff: float, period: float) -> float:
    """libfranka's first-order low-pass gain g (the weight of the new sample): h / (h + 1 / (2 pi f_c)), for a
    cut-off ``cutoff`` [Hz] > 0 at the tick ``period`` [s]; 0 (no filter) at cut-off 0."""
    return period / (period + 1.0 / (2.0 * math.pi * cutoff)) if cutoff > 0 else 0.0


@dataclasses.dataclass(frozen=True)
class DriverLawSettings:
    """What a driver does, in its users' units (``driver_law`` turns them into the pass's ``DriverLaw``)."""

    behaves: bool = True  # False: the guard alone (``!Direct`` in the arm: the watchdog's brake)
    lost_command_limit: int = 0  # [ticks] stop after this many in a row without a command (0: never)
    watchdog_age: float = 0.0  # [s] stop on a command older than this (0: never)
    command_expiry: float = 0.0  # [s] a command older than this gives way to damping (0: never)
    damping: float = 0.0  # [N m s/rad] the brake's and the expiry's D
    low_pass_cutoff: float = 0.0  # [Hz] libfranka's low-pass (0: none)
    torque_rate_limit: float = math.inf  # [N m/s] per joint (inf: none)
    count_after: float = 1.0  # [s] the rate limit's late count starts at this time


def driver_law(settings: DriverLawSettings, *, period: float, loss=None) -> DriverLaw:
    """The record of a driver's ``settings`` at the tick ``period`` [s], typed as the pass's one signature takes it;
    ``loss`` (ticks) bool, the ticks whose command is lost (``command_loss_mask``; None: none)."""
    g = low_pass_gain(settings.low_pass_cutoff, period)
    mask = np.zeros(1, dtype=np.bool_) if loss is None else np.asarray(loss, dtype=np.bool_)
    return DriverLaw(float(period), bool(settings.behaves), int(settings.lost_command_limit),
                     float(settings.watchdog_age), float(settings.command_expiry), float(settings.damping), float(g),
                     float(1 - g), float(settings.torque_rate_limit * period), float(settings.count_after), mask)


@_part
def _late(age, period, limit):
    """Whether a command ``age`` ticks old is older than ``limit`` [s] (> 0; 0: never)."""
    return limit > 0 and age * period > limit * (1 + 1e-9)


@_part
def _lost_command(out, held, command, fresh, law, n):
    """The command in use into out[n:2n] (the input when fresh, else the last), its age; returns whether the arm
    stops at this tick (latched: once stopped, stopped)."""
    m = n  # the memory's start
    s = m + 3 * n
    for i in range(n):
        out[m + i] = command[i] if fresh else held[m + i]
    age = 0.0 if fresh else held[s + AGE] + 1
    out[s + AGE] = age
    out[s + REUSED] = held[s + REUSED] + (0.0 if fresh else 1.0)
    stop = held[s + LATCH] > 0 or (law.lost_command_limit > 0 and age >= law.lost_command_limit) \
        or _late(age, law.period, law.watchdog_age)
    out[s + LATCH] = 1.0 if stop else 0.0
    out[s + STOPPED] = held[s + STOPPED] + (1.0 if stop else 0.0)
    return stop


@_part
def _expiry(out, held, velocity, law, n):
    """The torque out[:n] = -D q' when the command in use has expired (counted); else it stays the command in use."""
    s = 4 * n
    expired = _late(out[s + AGE], law.period, law.command_expiry)
    out[s + EXPIRED] = held[s + EXPIRED] + (1.0 if expired else 0.0)
    if expired:
        for i in range(n):
            out[i] = -law.damping * velocity[i]


@_part
def _low_pass(out, held, law, n):
    """The torque out[:n] = (1 - g) y[k-1] + g out[:n], into it and the memory's y (out[2n:3n]): Drake's
    LinearSystem's C x + D u."""
    y = 2 * n
    for i in range(n):
        filtered = (0.0 + law.keep * held[y + i]) + (0.0 + law.gain * out[i])
        out[y + i] = filtered
        out[i] = filtered


@_part
def _rate_limit(out, held, law, n, t):
    """The torque out[:n] moved from the last output toward itself by at most r h per joint, into it and the
    memory's last output (out[3n:4n]); counts the ticks it acted (and those at t >= count_after)."""
    last, s, step_max = 3 * n, 4 * n, law.max_step
    acted = False
    for i in range(n):
        step = out[i] - held[last + i]
        if not abs(step) <= step_max:
            limited = held[last + i] + (step_max if step > step_max else -step_max)
            acted = acted or limited != out[i]
            out[i] = limited
        out[last + i] = out[i]
    out[s + ACTED] = held[s + ACTED] + (1.0 if acted else 0.0)
    late = acted and t >= law.count_after - 1e-12
    out[s + LATE] = held[s + LATE] + (1.0 if late else 0.0)


@_top
def driver_pass(out, held, command, arrived, state, fault, gravity, law):
    """One tick into ``out`` (n + ``memory_size(n)``): the torque to apply (n) [N m], then the next memory, from
    ``held`` (the last tick's ``out``; zeros before the first), the ``command`` (n) [N m], ``arrived`` (1: 1 when a
    command came this tick), the plant's ``state`` (2n: q [rad], q' [rad/s]), ``fault`` (1: the arm's watchdog) and
    ``gravity`` (n) [N m] (g(q); zeros without gravity compensation). The tick is the memory's count, not the
    context's time, so that the pass depends on its inputs alone."""
    n = command.size
    s = 4 * n
    k = held[s + TICK]
    out[s + TICK] = k + 1
    for j in range(3 * n):  # a part that does not act keeps its memory
        out[n + j] = held[n + j]
    for j in range(1, SCALARS):
        out[s + j] = held[s + j]
    velocity = state[n:]
    stop = False
    if law.behaves:
        index = min(int(k), law.loss.size - 1)
        dropped = law.loss[index]
        out[s + DROPPED] = held[s + DROPPED] + (1.0 if dropped else 0.0)
        stop = _lost_command(out, held, command, arrived[0] > 0 and not dropped, law, n)
        for i in range(n):
            out[i] = out[n + i]
        _expiry(out, held, velocity, law, n)
        if law.gain > 0:
            _low_pass(out, held, law, n)
        if law.max_step < math.inf:
            _rate_limit(out, held, law, n, k * law.period)
    else:
        for i in range(n):
            out[i] = command[i]
    braking = fault[0] > 0 or stop
    out[s + BRAKED] = held[s + BRAKED] + (1.0 if braking else 0.0)
    if braking:  # the command is gone; the driver still compensates gravity
        for i in range(n):
            out[i] = -law.damping * velocity[i]
    for i in range(n):
        out[i] = out[i] + gravity[i]


def memory_scalar(out: np.ndarray, num_joints: int, index: int) -> float:
    """The memory's scalar ``index`` (``TICK`` ... ``DROPPED``) in a pass's output, or the held one, for
    ``num_joints``: after the torque and the memory's three vectors."""
    return float(out[4 * num_joints + index])


def stopped(out: np.ndarray, num_joints: int) -> bool:
    """Whether the pass that wrote ``out`` stopped the arm (the lost-command policy's latch)."""
    return memory_scalar(out, num_joints, LATCH) > 0


def warm_call() -> tuple:
    """(``driver_pass``, arguments of the types ``DriverLaw`` passes), for ``laws.kernel_cache.load``."""
    n, one = 1, np.zeros(1)
    law = driver_law(DriverLawSettings(), period=0.001, loss=command_loss_mask(0.0, 0, 2))
    return driver_pass, (np.zeros(n + memory_size(n)), np.zeros(n + memory_size(n)), one, one, np.zeros(2), one,
                         one, law)
