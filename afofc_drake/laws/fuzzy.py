"""Membership functions and the normalised fuzzy basis xi(x) of eq. (3). Plain numpy, no Drake.

Product inference, centre-average defuzzifier, singleton fuzzifier, over the full grid of rules
(``FuzzyBasis``, the paper's) or per joint (``PerJointBasis``, 25 rules a joint).
Because the rule grid is an outer product, the normaliser factorises:
sum_k prod_i mu_i(k) = prod_i sum_j mu_ij, so xi is the outer product of the per-input
normalised memberships. An input whose memberships all underflow (far outside every set) is
normalised in the log domain instead, so xi stays finite and sums to one.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from afofc_drake.validation import InputError, require_finite

GAUSS = "gauss"
_TINY = 1e-250  # below this a per-input membership sum is treated as underflowed
SIG = "sig"


def gauss(x, c: float, s: float):
    """exp(-((x - c) / s)^2), s > 0."""
    return np.exp(-(((np.asarray(x, dtype=float) - c) / s) ** 2))


def sig(x, c: float, w: float):
    """1 / (1 + exp((x - c) / w)), w != 0; computed without overflow (far away it is 0 or 1)."""
    z = (np.asarray(x, dtype=float) - c) / w
    return np.exp(-np.logaddexp(0.0, z))


@dataclasses.dataclass(frozen=True)
class MembershipFunction:
    """One fuzzy set: ``gauss`` with centre c and width s, or ``sig`` with centre c and slope w."""

    kind: str  # "gauss" or "sig"
    c: float  # centre, in the unit of its input (rad or rad/s)
    width: float  # gauss: s > 0; sig: w != 0 (w < 0 rises with x, w > 0 falls)

    def __post_init__(self):
        require_finite("membership centre c", self.c)
        require_finite("membership width", self.width)
        if self.kind == GAUSS and not self.width > 0:
            raise InputError(f"gauss width s must be > 0, got {self.width!r}")
        if self.kind == SIG and self.width == 0:
            raise InputError("sig width w must be != 0, got 0")
        if self.kind not in (GAUSS, SIG):
            raise InputError(f"membership kind must be 'gauss' or 'sig', got {self.kind!r}")

    def __call__(self, x):
        return gauss(x, self.c, self.width) if self.kind == GAUSS else sig(x, self.c, self.width)


class FuzzyBasis:
    """xi(x) over the full grid of rules for ``sets[i]`` = the fuzzy sets of input i.

    Rule order is the C order of the outer product over the inputs in their given order:
    ``xi(x).reshape([len(s) for s in sets])[a, b, ...]`` is the rule (set a of input 0, ...).
    """

    def __init__(self, sets: list[list[MembershipFunction]]):
        if not sets or any(len(s) == 0 for s in sets):
            raise InputError("FuzzyBasis needs at least one input with at least one set each")
        self.sets = [list(s) for s in sets]
        self.shape = tuple(len(s) for s in sets)
        self.num_inputs = len(sets)
        self.num_rules = int(np.prod(self.shape))
        flat = [mf for s in sets for mf in s]
        self._input_of = np.repeat(np.arange(self.num_inputs), self.shape)
        self._c = np.array([mf.c for mf in flat])
        self._inv_w = 1.0 / np.array([mf.width for mf in flat])
        self._is_gauss = np.array([mf.kind == GAUSS for mf in flat])
        self._gauss = np.flatnonzero(self._is_gauss)
        self._sig = np.flatnonzero(~self._is_gauss)
        self._bounds = np.cumsum((0,) + self.shape)
        self._uniform = len(set(self.shape)) == 1

    def _scaled(self, x) -> np.ndarray:
        return (np.asarray(x, dtype=float)[self._input_of] - self._c) * self._inv_w

    def log_memberships(self, x) -> np.ndarray:
        """log mu of every set of every input, concatenated in input order."""
        z = self._scaled(x)
        out = np.empty_like(z)
        out[self._gauss] = -z[self._gauss] ** 2
        out[self._sig] = -np.logaddexp(0.0, z[self._sig])
        return out

    def _split(self, flat: np.ndarray) -> list[np.ndarray]:
        if self._uniform:
            return list(flat.reshape(self.num_inputs, self.shape[0]))
        return [flat[self._bounds[i]:self._bounds[i + 1]] for i in range(self.num_inputs)]

    def normalised_memberships(self, x) -> list[np.ndarray]:
        """Per input, mu_ij / sum_j mu_ij (each sums to one)."""
        z = self._scaled(x)
        # Both forms on all sets, then pick: cheaper than fancy-indexed assignment for ~20 sets.
        # Clipped exponent: exp(700) is finite, so the sigmoid never overflows; beyond, it is ~0.
        mu = np.where(self._is_gauss, np.exp(-z * z), 1.0 / (1.0 + np.exp(np.minimum(z, 700.0))))
        if self._uniform:
            rows = mu.reshape(self.num_inputs, self.shape[0])
            sums = rows.sum(axis=1)
            if sums.min() > _TINY:
                return rows / sums[:, None]
        else:
            parts = self._split(mu)
            if min(p.sum() for p in parts) > _TINY:
                return [p / p.sum() for p in parts]
        # Far outside every set of some input: normalise in the log domain instead.
        out = []
        for seg in self._split(self.log_memberships(x)):
            m = np.exp(seg - seg.max())
            out.append(m / m.sum())
        return out

    def __call__(self, x) -> np.ndarray:
        """xi(x), shape (num_rules,): non-negative, sums to one."""
        x = np.asarray(x, dtype=float)
        if x.shape != (self.num_inputs,):
            raise InputError(f"fuzzy input x must have {self.num_inputs} entries, got shape {x.shape}")
        factors = self.normalised_memberships(x)
        # Outer products pairwise (a tree), cheaper than a left-to-right chain; C order is kept.
        # Equal-sized rows are paired all at once, one batched outer product per tree level.
        while isinstance(factors, np.ndarray) and factors.shape[0] > 1 and factors.shape[0] % 2 == 0:
            k = factors.shape[0]
            factors = (factors[0::2, :, None] * factors[1::2, None, :]).reshape(k // 2, -1)
        factors = list(factors)
        while len(factors) > 1:
            paired = [(a[:, None] * b).ravel() for a, b in zip(factors[::2], factors[1::2])]
            factors = paired + ([factors[-1]] if len(factors) % 2 else [])
        return factors[0]


def paper_position_sets(centre: float = 0.0) -> list[MembershipFunction]:
    """The paper's five sets on a joint position [rad] (Section V), shifted to ``centre`` [rad]."""
    return [MembershipFunction(SIG, centre - 0.75, 0.1), MembershipFunction(GAUSS, centre - 0.5, 0.3),
            MembershipFunction(GAUSS, centre, 0.3), MembershipFunction(GAUSS, centre + 0.5, 0.3),
            MembershipFunction(SIG, centre + 0.75, -0.1)]


def paper_velocity_sets() -> list[MembershipFunction]:
    """The paper's five sets on a joint velocity [rad/s] (Section V)."""
    return [MembershipFunction(SIG, -1.13, 0.2), MembershipFunction(GAUSS, -0.75, 0.45),
            MembershipFunction(GAUSS, 0.0, 0.45), MembershipFunction(GAUSS, 0.75, 0.45),
            MembershipFunction(SIG, 1.13, -0.2)]


def _centres(num_joints: int, home) -> np.ndarray:
    home = np.zeros(num_joints) if home is None else require_finite("home posture", home).reshape(-1)
    if home.shape != (num_joints,):
        raise InputError(f"home posture must have {num_joints} entries, got {home.size}")
    return home


def paper_basis(num_joints: int = 2, home=None) -> FuzzyBasis:
    """The paper's basis over x = (q1, ..., qn, q1', ..., qn'): 5^(2n) rules (625 for n = 2).

    ``home`` [rad] (default 0) shifts each joint's position sets to its home posture.
    """
    home = _centres(num_joints, home)
    return FuzzyBasis([paper_position_sets(c) for c in home] + [paper_velocity_sets() for _ in range(num_joints)])


class PerJointBasis:
    """Joint j's rules over its own (q_j, q_j') only: R = 25 rules a joint, 25 n parameters in all.

    Input x = (q1, ..., qn, q1', ..., qn') as for ``paper_basis``. ``__call__`` returns Xi (n, R):
    row j is joint j's normalised basis, in the C order of (position set, velocity set), i.e. row j
    equals ``FuzzyBasis([paper_position_sets(home_j), paper_velocity_sets()])((q_j, q_j'))``.

    Effect on the Lyapunov argument: the adaptation still cancels the Theta~ term exactly
    (s^T Theta~^T xi becomes sum_j s_j Theta~_j^T xi_j, cancelled by Theta_j' = Gd xi_j s_j), but the
    best approximator Theta* now lives in a smaller class, sums of per-joint functions of (q_j, q_j').
    The coupling of tau*_j on the other joints' states is not representable, so it moves into the
    approximation error w_e, which is larger and no longer shrinks with more rules; the ultimate
    bound on e grows with sup |w_e|, and the robust term theta_s tanh(s / eps0) must dominate it.
    Universal approximation of tau* is lost; uniform ultimate boundedness is kept as long as
    |w_e| stays below theta_s's bound on the region of interest.
    """

    def __init__(self, num_joints: int, home=None):
        self.n = num_joints
        self._grid = paper_basis(num_joints, home)  # same sets; only its per-input memberships are used
        self.sets_per_input = self._grid.shape[0]
        self.num_inputs = 2 * num_joints
        self.num_rules = self.sets_per_input**2  # per joint

    def __call__(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if x.shape != (self.num_inputs,):
            raise InputError(f"fuzzy input x must have {self.num_inputs} entries, got shape {x.shape}")
        rows = np.asarray(self._grid.normalised_memberships(x))  # (2n, 5): positions then velocities
        n = self.n
        return (rows[:n, :, None] * rows[n:, None, :]).reshape(n, self.num_rules)


class AdditiveBasis:
    """Every joint reads every joint: one xi shared by all joints, the per-joint blocks side by side, over n.

    Input x as for ``paper_basis``. ``__call__`` returns xi (R,), R = 25 n: block i (entries 25 i ... 25 i + 24)
    is ``PerJointBasis`` row i, joint i's own (q_i, q_i') basis, divided by n. Joint j's output is then
    tau_d,j = Theta[:, j]^T xi = (1/n) sum_i Theta_ij^T xi_i: a sum over all joints of 25-rule blocks, 25 n^2
    parameters in all (1225 on 7 joints).

    Effect on the Lyapunov argument: xi is one vector shared by every joint and sums to one, as the paper's
    full grid, so its argument and the bound |tau_d| <= max |Theta| hold as they are. The approximators are the
    additive models, sums of functions of each joint's own (q_i, q_i'): a joint's torque now follows the other
    joints' states, but not their products (the full grid's), which stay in the approximation error w_e.
    """

    def __init__(self, num_joints: int, home=None):
        self.n = num_joints
        self._per_joint = PerJointBasis(num_joints, home)
        self._grid = self._per_joint._grid
        self.num_inputs = 2 * num_joints
        self.num_rules = self._per_joint.num_rules * num_joints  # shared by every joint

    def __call__(self, x) -> np.ndarray:
        return self._per_joint(x).reshape(-1) / self.n


RULE_BASES = ("full", "per_joint", "additive")
MAX_FULL_GRID_RULES = 5**6  # 15625 rules (3 joints); 5^(2n) beyond that is too many to integrate


def full_grid_rules(num_joints: int) -> int:
    """Rules of the paper's full grid over (q, q'), 5 sets an input."""
    return 5 ** (2 * num_joints)


def check_rule_base(kind: str, num_joints: int, name: str = "fuzzy.rule_base") -> None:
    """Raise InputError for an unknown structure or a full grid above ``MAX_FULL_GRID_RULES``."""
    if kind not in RULE_BASES:
        raise InputError(f"{name} must be one of {RULE_BASES}, got {kind!r}")
    if kind == "full" and full_grid_rules(num_joints) > MAX_FULL_GRID_RULES:
        raise InputError(f"{name}: the full grid for {num_joints} joints has 5^{2 * num_joints} = "
                         f"{full_grid_rules(num_joints)} rules, above the limit {MAX_FULL_GRID_RULES}; "
                         "use rule_base: per_joint")


def make_rule_base(kind: str, num_joints: int, home=None) -> FuzzyBasis | PerJointBasis | AdditiveBasis:
    """``full``: the paper's grid (one xi shared by every joint); ``per_joint``: ``PerJointBasis``; ``additive``:
    ``AdditiveBasis``."""
    check_rule_base(kind, num_joints)
    if kind == "full":
        return paper_basis(num_joints, home)
    return PerJointBasis(num_joints, home) if kind == "per_joint" else AdditiveBasis(num_joints, home)
