"""The sampled high-gain observer's step (eq. 13), compiled with numba: the first half of the sampled output-feedback
fuzzy controller's tick (``systems.observed_controller_law``), whose second half is ``controller_kernel``'s
``controller_pass``. A file of its own: numba's cache is keyed by the source file of the cached function, and nothing
here calls into ``controller_kernel`` (nor the reverse), so neither kernel's cache goes stale when the other changes;
and the sampled form shares ``controller_pass``'s compile with the continuous one."""

from typing import NamedTuple

import numpy as np
from numba import njit


class Observer(NamedTuple):
    """Eq. (13) sampled, a discrete linear system of its state z (2n) and input e1 = q_d - q (n): e_hat[k] = C z + D e1,
    z <- A z + B e1 (the exact ZOH step: C = A = Ad, D = B = Bd; ``systems.high_gain_observer.sampled_observer``)."""

    A: np.ndarray  # (2n x 2n) [-]
    B: np.ndarray  # (2n x n) [-, 1/s]
    C: np.ndarray  # (2n x 2n) [-]
    D: np.ndarray  # (2n x n) [-, 1/s]


def observer_record(A, B, C, D) -> Observer:
    """C-contiguous float64 copies: the layout the kernel's one signature takes."""
    return Observer(*(np.ascontiguousarray(m, dtype=float).copy() for m in (A, B, C, D)))


@njit(no_cpython_wrapper=True, no_cfunc_wrapper=True, error_model="numpy")
def linear_step_into(out, at, M, z, z_at, N, q, x_desired):
    """Into ``out`` at ``at`` (2n): M z + N e1, z read at ``z_at``, e1 = q_d - q (as Drake's MatrixGain [I 0 -I] gives
    it); each product summed column after column from zero, then the two added, as Drake's LinearSystem forms
    C x + D u and A x + B u: the same numbers to the last bit."""
    rows, n = M.shape[0], q.size
    for i in range(rows):
        total = 0.0
        for k in range(rows):
            total += M[i, k] * z[z_at + k]
        drive = 0.0
        for k in range(n):
            drive += N[i, k] * (x_desired[k] - q[k])
        out[at + i] = total + drive


@njit(cache=True, error_model="numpy")
def observer_pass(out, q, x_desired, held, observer):
    """``ObservedControllerLaw``'s observer step, before its ``controller_pass``: into ``out`` (m + 4 n: the law's
    output, ``controller_pass``'s m = 5 n + R n + 1 entries, then e_hat, then z_next) e_hat = C z + D e1 at m and
    z_next = A z + B e1 at m + 2 n, z read at m + 2 n of ``held`` (the last tick's ``out``), from the measured ``q``
    (n) and ``x_desired`` (2n)."""
    n = q.size
    m = out.size - 4 * n
    linear_step_into(out, m, observer.C, held, m + 2 * n, observer.D, q, x_desired)
    linear_step_into(out, m + 2 * n, observer.A, held, m + 2 * n, observer.B, q, x_desired)


def warm_call() -> tuple:
    """(``observer_pass``, arguments of the types ``ObservedControllerLaw`` passes), for ``laws.kernel_cache.load``."""
    f = np.zeros(1)
    observer = observer_record(np.zeros((2, 2)), np.zeros((2, 1)), np.zeros((2, 2)), np.zeros((2, 1)))
    return observer_pass, (np.zeros(11), f, np.zeros(2), np.zeros(11), observer)
