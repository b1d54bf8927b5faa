"""The typed records the compiled kernels of ``laws.controller_kernel`` take (``typing.NamedTuple``, which numba
passes as tuples), their builders, and the kernels' warm-up calls: plain Python, no compiled code, so that a change
here leaves numba's cache of the kernels valid (a record's fields are its type: another layout is another
signature).

``Basis``, ``Law``, ``Robust``, ``Assembly``, ``Observer`` and ``Controller`` (bundling the first four) hold a
controller's parameters; ``Workspace`` holds a pass's scratch buffers, so that a tick allocates nothing. Every
builder makes C-contiguous float64 (int64, bool) copies: the layout each kernel's one signature takes.
"""

from typing import NamedTuple

import numpy as np

from afofc_drake.laws.controller_kernel import (
    ADDITIVE,
    GRID,
    PER_JOINT,
    controller_pass,
    fuzzy_pass,
    observed_pass,
    robust_pass,
)
from afofc_drake.laws.fuzzy import AdditiveBasis, FuzzyBasis, PerJointBasis


class Basis(NamedTuple):
    """The fuzzy sets, flat: set k reads input ``input_of[k]``, centre ``c[k]``, 1 / width ``inv_w[k]``, a Gaussian
    where ``is_gauss[k]`` (else a sigmoid); input i's sets are ``bounds[i]`` ... ``bounds[i + 1] - 1``."""

    input_of: np.ndarray  # (m) int64
    c: np.ndarray  # (m) [rad or rad/s]
    inv_w: np.ndarray  # (m) [1/rad or s/rad]
    is_gauss: np.ndarray  # (m) bool
    bounds: np.ndarray  # (inputs + 1) int64
    layout: int  # GRID, PER_JOINT or ADDITIVE
    num_joints: int  # n for PER_JOINT and ADDITIVE, 0 for GRID


class Law(NamedTuple):
    """Theta's projected law (eq. 6): Theta' = Proj(Theta, Gd_j xi s_j) in the box [lo, hi] widened by delta."""

    gamma: np.ndarray  # (n) [-] the per-joint gains Gd c_j
    lo: float  # [N m]
    hi: float  # [N m]
    delta: float  # [N m]
    h: float  # [s] 0: the rate; > 0: the sampled step, clipped to [lo - delta, hi + delta]


class Robust(NamedTuple):
    """The robust term tau_s = theta_s tanh(s / eps0) and theta_s's projected law (eq. 16)."""

    eps0: float  # [-] the width of tanh(s / eps0), in the unit of s
    gamma: float  # [-] Gs
    lo: float  # [N m]
    hi: float  # [N m]
    delta: float  # [N m]
    h: float  # [s] as ``Law.h``


class Assembly(NamedTuple):
    """s = S e and tau = K clip(b tau_d + tau_s, -S, S) (eqs. 8, 17)."""

    sliding: np.ndarray  # (n x 2n) [-] S = phi_g0 B^T P
    budget: np.ndarray  # (n) [-] b
    limit: np.ndarray  # (n) [N m] S
    scale: np.ndarray  # (n x n) [-] K
    scaled: bool  # False: K = I (not applied)


class Observer(NamedTuple):
    """Eq. (13) sampled, a discrete linear system of its state z (2n) and input e1 = q_d - q (n): e_hat[k] = C z + D e1,
    z <- A z + B e1 (the exact ZOH step: C = A = Ad, D = B = Bd; ``systems.high_gain_observer.sampled_observer``)."""

    A: np.ndarray  # (2n x 2n) [-]
    B: np.ndarray  # (2n x n) [-, 1/s]
    C: np.ndarray  # (2n x 2n) [-]
    D: np.ndarray  # (2n x n) [-, 1/s]


class Workspace(NamedTuple):
    """Scratch buffers a pass writes and reads within one call (``workspace``): no allocation a tick."""

    mu: np.ndarray  # (m) the normalised memberships
    xi: np.ndarray  # (R, or n R per joint) xi
    spare: np.ndarray  # (R) the full grid's other level
    sizes: np.ndarray  # (inputs + 1) int64: the grid's factor sizes
    s: np.ndarray  # (n) [-] s = S e


class Controller(NamedTuple):
    """What ``controller_pass`` takes besides its signals."""

    basis: Basis
    law: Law
    robust: Robust
    assembly: Assembly


def _floats(values) -> np.ndarray:
    """A C-contiguous float64 copy: the layout the kernels' one signature takes."""
    return np.ascontiguousarray(values, dtype=float).copy()


def basis_record(basis: FuzzyBasis | PerJointBasis | AdditiveBasis) -> Basis:
    """``basis`` as the kernels take it."""
    grid = basis if isinstance(basis, FuzzyBasis) else basis._grid
    layout = PER_JOINT if isinstance(basis, PerJointBasis) else ADDITIVE if isinstance(basis, AdditiveBasis) else GRID
    return Basis(grid._input_of.astype(np.int64), _floats(grid._c), _floats(grid._inv_w),
                 grid._is_gauss.astype(np.bool_), np.asarray(grid._bounds, dtype=np.int64), layout,
                 int(basis.n) if layout != GRID else 0)


def observer_record(A, B, C, D) -> Observer:
    """C-contiguous float64 copies: the layout the kernel's one signature takes."""
    return Observer(*(_floats(m) for m in (A, B, C, D)))


def workspace(basis: Basis, num_joints: int) -> Workspace:
    """Buffers for a pass of ``basis`` (``basis_record``) on ``num_joints`` joints."""
    if basis.layout == GRID:
        rules = int(np.prod(np.diff(basis.bounds)))
    else:
        width = int(basis.bounds[1] - basis.bounds[0])
        rules = basis.num_joints * width * width
    return Workspace(np.zeros(basis.c.size), np.zeros(rules), np.zeros(rules), basis.bounds.copy(),
                     np.zeros(num_joints))


def law_record(gamma, lo: float, hi: float, delta: float, h: float) -> Law:
    return Law(_floats(gamma), float(lo), float(hi), float(delta), float(h))


def robust_record(eps0: float, gamma: float, lo: float, hi: float, delta: float, h: float) -> Robust:
    return Robust(float(eps0), float(gamma), float(lo), float(hi), float(delta), float(h))


def assembly_record(sliding, budget, limit, scale=None) -> Assembly:
    """K = ``scale`` (None: the identity, not applied)."""
    n = len(budget)
    return Assembly(_floats(sliding), _floats(budget), _floats(limit), np.eye(n) if scale is None else _floats(scale),
                    scale is not None)


def controller_record(basis, law: Law, robust: Robust, assembly: Assembly) -> Controller:
    """``Controller`` from a rule base (``laws.fuzzy``) and the three records."""
    return Controller(basis_record(basis), law, robust, assembly)


def _tiny_basis() -> Basis:
    i = np.zeros(1, dtype=np.int64)
    return Basis(i, np.zeros(1), np.ones(1), np.zeros(1, dtype=np.bool_), np.array([0, 1], dtype=np.int64), GRID, 0)


def warm_calls() -> tuple:
    """(kernel, arguments of the types the systems pass) for ``controller_pass``, ``observed_pass``, ``fuzzy_pass``
    and ``robust_pass``:
    what ``laws.kernel_cache.load`` calls to load each from numba's cache (or compile it) before a loop's first
    evaluation."""
    f, two, basis = np.zeros(1), np.zeros(2), _tiny_basis()
    law, robust, work = law_record(f, -1.0, 1.0, 0.1, 0.0), robust_record(1.0, 1.0, -1.0, 1.0, 0.1, 0.0), \
        workspace(basis, 1)
    controller = Controller(basis, law, robust, assembly_record(np.zeros((1, 2)), f, f))
    observer = observer_record(np.zeros((2, 2)), np.zeros((2, 1)), np.zeros((2, 2)), np.zeros((2, 1)))
    return ((controller_pass, (np.zeros(7), two, f, two, f, f, controller, work)),
            (observed_pass, (np.zeros(11), np.zeros(14), observer, controller, work)),
            (fuzzy_pass, (two, f, f, f, basis, law, work)), (robust_pass, (two, 0.0, f, robust)))
