"""The adaptive fuzzy law's arithmetic as one block: what AdaptiveFuzzyController computes in Python."""

import dataclasses

from pydrake.systems.framework import LeafSystem

from afofc_drake.laws import controller_kernel, kernel_cache
from afofc_drake.laws.adaptation import box_bound, check_box
from afofc_drake.laws.fuzzy import AdditiveBasis, FuzzyBasis, PerJointBasis, check_rule_base
from afofc_drake.laws.kernel_records import basis_record, law_record, workspace
from afofc_drake.validation import CheckContext, InputError, require_positive


@dataclasses.dataclass
class FuzzyConfig:
    """The fuzzy approximator's adaptation and its consequents' box (eqs. 3, 6)."""

    gamma: float = 3000.0  # [-] adaptation gain Gd (Theta' = Proj(Gd xi s^T))
    lo: float = -10.0  # [N m] lower bound of every consequent
    hi: float = 10.0  # [N m] upper bound of every consequent
    delta: float = 0.1  # [N m] projection boundary width
    theta0: float = 0.0  # [N m] initial value of every consequent
    # true: Theta(0) from the model instead, joint j's consequents all equal to its share of the torque that holds
    # the arm at home (laws.adaptation.warm_consequents), so that the first torque holds the arm where it starts at
    # rest; theta0 is then not read
    warm_start: bool = False
    # [-] in [0, 1]: how far a joint's adaptation speeds up with its budget factor b_j (the box's widening for its
    # load): its gain Gd b_j^(r - 1), so that b_j Theta_j moves at Gd b_j^r (laws.joint_scale.adaptation_gains). 0 (the
    # paper's law on the wider box): at Gd on every joint; read only where the budget widens a box
    rate_follows_budget: float = 0.0
    # "full": the paper's 5^(2n) grid; "per_joint": 25 rules a joint (PerJointBasis); "additive": every joint
    # reads every joint's 25-rule block (AdditiveBasis, 25 n rules shared)
    rule_base: str = "full"

    def validate(self, context: CheckContext) -> None:
        prefix = context.prefix
        require_positive(f"{prefix}.gamma", self.gamma)
        check_box(prefix, self.lo, self.hi, self.delta, "theta0", self.theta0)
        if not isinstance(self.warm_start, bool):
            raise InputError(f"{prefix}.warm_start must be true or false, got {self.warm_start!r}")
        if self.warm_start and self.theta0 != 0:
            raise InputError(f"{prefix}.theta0 is not read with warm_start: true (Theta(0) comes from the model), "
                             f"got {self.theta0!r}")
        check_rule_base(self.rule_base, context.num_joints, f"{prefix}.rule_base")
        if not 0.0 <= self.rate_follows_budget <= 1.0:
            raise InputError(f"{prefix}.rate_follows_budget must be in [0, 1], got {self.rate_follows_budget!r}")

    def torque_bound(self) -> float:
        """S1 >= max |tau_d|: xi sums to one, so |tau_d| <= max |Theta| <= max(|lo|, |hi|) + delta."""
        return box_bound(self.lo, self.hi, self.delta)


class FuzzyLaw(LeafSystem):
    """tau_d = Theta^T xi(x), eq. (3), and Theta's law, eq. (6), at the Theta it is given (no state of its own).

    Inputs ``x`` (the fuzzy input, basis.num_inputs), ``s`` (n) and ``theta`` (R n) [N m].
    Output ``tau_d_and_rate`` (n + R n): tau_d [N m], then
    - ``sample_period`` = 0: Theta' = Proj(Theta, Gd_j xi s_j) column by column [N m / s];
    - ``sample_period`` h > 0: Theta_next = clip(Theta + h Proj(...), lo - delta, hi + delta) [N m]
      (``adaptation.projected_step``).
    One output, so that a derivative evaluation (or a tick) enters Python once, and one compiled call
    (``laws.controller_kernel.fuzzy_pass``) computes the basis and both parts. ``gamma`` (n): the per-joint gains
    Gd c_j.
    """

    def __init__(self, basis: FuzzyBasis | PerJointBasis | AdditiveBasis, params: FuzzyConfig, num_joints: int,
                 gamma, sample_period: float = 0.0):
        super().__init__()
        self.params, self.h = params, float(sample_period)
        self._basis, self._law = basis_record(basis), law_record(gamma, params.lo, params.hi, params.delta, self.h)
        self._work = workspace(self._basis, num_joints)  # scratch, written within a call
        kernel_cache.load(kernel_cache.warm_call(controller_kernel.fuzzy_pass))
        self.x_port = self.DeclareVectorInputPort("x", basis.num_inputs)
        self.s_port = self.DeclareVectorInputPort("s", num_joints)
        self.theta_port = self.DeclareVectorInputPort("theta", basis.num_rules * num_joints)
        self.DeclareVectorOutputPort("tau_d_and_rate", num_joints * (1 + basis.num_rules), self._calc,
                                     prerequisites_of_calc={self.x_port.ticket(), self.s_port.ticket(),
                                                            self.theta_port.ticket()})

    def _calc(self, context, output):
        # Into the output's own buffer (a writable view of it): no array returned, no copy.
        controller_kernel.fuzzy_pass(output.get_mutable_value(), self.x_port.Eval(context),
                                     self.theta_port.Eval(context), self.s_port.Eval(context), self._basis, self._law,
                                     self._work)
