"""The adaptive fuzzy law's arithmetic as one block: what AdaptiveFuzzyController computes in Python."""

import dataclasses

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, ContinuousStateIndex, LeafSystem, ValueProducer

from afofc_drake.laws import kernels
from afofc_drake.laws.adaptation import box_bound, check_box
from afofc_drake.laws.fuzzy import AdditiveBasis, FuzzyBasis, PerJointBasis, check_rule_base
from afofc_drake.validation import require_positive


@dataclasses.dataclass
class FuzzyConfig:
    """The fuzzy approximator's adaptation and its consequents' box (eqs. 3, 6)."""

    gamma: float = 3000.0  # [-] adaptation gain Gd (Theta' = Proj(Gd xi s^T))
    lo: float = -10.0  # [N m] lower bound of every consequent
    hi: float = 10.0  # [N m] upper bound of every consequent
    delta: float = 0.1  # [N m] projection boundary width
    theta0: float = 0.0  # [N m] initial value of every consequent
    # "full": the paper's 5^(2n) grid; "per_joint": 25 rules a joint (PerJointBasis); "additive": every joint
    # reads every joint's 25-rule block (AdditiveBasis, 25 n rules shared)
    rule_base: str = "full"

    def validate(self, num_joints: int, prefix: str = "fuzzy") -> None:
        require_positive(f"{prefix}.gamma", self.gamma)
        check_box(prefix, self.lo, self.hi, self.delta, "theta0", self.theta0)
        check_rule_base(self.rule_base, num_joints, f"{prefix}.rule_base")

    def torque_bound(self) -> float:
        """S1 >= max |tau_d|: xi sums to one, so |tau_d| <= max |Theta| <= max(|lo|, |hi|) + delta."""
        return box_bound(self.lo, self.hi, self.delta)


class FuzzyLaw(LeafSystem):
    """tau_d = Theta^T xi(x), eq. (3), and Theta's law, eq. (6), with Theta its own state.

    Inputs ``x`` (the fuzzy input, basis.num_inputs) and ``s`` (n). State Theta (R n) [N m], from ``theta0``:
    - ``sample_period`` = 0: continuous, Theta' = Proj(Theta, Gd_j xi s_j) column by column [N m / s];
    - ``sample_period`` h > 0: discrete, stepped every h to clip(Theta + h Proj(...), lo - delta, hi + delta)
      (``adaptation.projected_step``) from the x and s that the torque held over the tick was computed from.
    Outputs ``tau_d`` (n) [N m] and ``theta`` (R n) [N m] (the state).
    One cache entry holds tau_d and Theta' (or Theta_next) from one compiled call
    (``laws.kernels.CompiledBasis.law``, the basis and both parts), which the output and the derivatives (or the
    tick's update) both read: an evaluation (or a tick) enters Python once, and Theta's 1250 numbers (the paper's
    grid) travel through no port. ``gamma`` (n): the per-joint gains Gd c_j.
    """

    def __init__(self, basis: FuzzyBasis | PerJointBasis | AdditiveBasis, params: FuzzyConfig, num_joints: int,
                 gamma, theta0, sample_period: float = 0.0):
        super().__init__()
        self.params, self.h, self._gamma = params, float(sample_period), np.asarray(gamma, dtype=float)
        self.n = num_joints
        self._compiled = kernels.CompiledBasis(basis)
        theta0 = np.asarray(theta0, dtype=float).reshape(-1)
        self.x_port = self.DeclareVectorInputPort("x", basis.num_inputs)
        self.s_port = self.DeclareVectorInputPort("s", num_joints)
        if self.h > 0:
            state = self.DeclareDiscreteState(BasicVector(theta0))
            self.DeclarePeriodicDiscreteUpdateEvent(self.h, 0.0, self._step)
        else:
            self.DeclareContinuousState(BasicVector(theta0))
            state = ContinuousStateIndex(0)
        self._law = self.DeclareCacheEntry(
            "tau_d_and_rate", ValueProducer(allocate=AbstractValue.Make(np.zeros(theta0.size + num_joints)).Clone,
                                            calc=self._calc_law),
            {self.x_port.ticket(), self.s_port.ticket(), self.all_state_ticket()})
        self.DeclareVectorOutputPort("tau_d", num_joints, self._calc_tau, prerequisites_of_calc={self._law.ticket()})
        self.DeclareStateOutputPort("theta", state)

    def _theta(self, context) -> np.ndarray:
        return (context.get_discrete_state(0) if self.h > 0 else context.get_continuous_state_vector()).CopyToVector()

    def _calc_law(self, context, value):
        p = self.params
        value.set_value(self._compiled.law(self.x_port.Eval(context), self._theta(context), self.s_port.Eval(context),
                                           self._gamma, p.lo, p.hi, p.delta, self.h))

    def _calc_tau(self, context, output):
        output.SetFromVector(self._law.Eval(context)[:self.n])

    def _step(self, context, discrete_state):
        discrete_state.set_value(0, self._law.Eval(context)[self.n:])

    @classmethod
    def make(cls, *args, sample_period: float = 0.0, **kwargs) -> "FuzzyLaw":
        """The sampled form (h > 0), or the continuous one (``ContinuousFuzzyLaw``)."""
        return (cls if sample_period > 0 else ContinuousFuzzyLaw)(*args, sample_period=sample_period, **kwargs)


class ContinuousFuzzyLaw(FuzzyLaw):
    """``FuzzyLaw`` with its state's derivatives: the continuous form. (Drake asks every leaf system of a Diagram
    for its derivatives at each integrator stage; the sampled form has no such method, so that a sampled loop with
    a continuous plant does not enter Python for them.)"""

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives.get_mutable_vector().SetFromVector(self._law.Eval(context)[self.n:])
