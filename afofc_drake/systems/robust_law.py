"""The robust term's arithmetic as one block: what RobustAdaptiveTerm computes in Python."""

import dataclasses

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, ContinuousStateIndex, LeafSystem, ValueProducer

from afofc_drake.laws import kernels
from afofc_drake.laws.adaptation import box_bound, check_box
from afofc_drake.validation import require_positive


@dataclasses.dataclass
class RobustConfig:
    """The robust term tau_s = theta_s tanh(s / eps0) and theta_s's box (eq. 16)."""

    gamma: float = 3000.0  # [-] adaptation gain Gs
    eps0: float = 0.001  # [-] width of tanh(s / eps0), same unit as s
    lo: float = -10.0  # [N m] lower bound of theta_s
    hi: float = 10.0  # [N m] upper bound of theta_s
    delta: float = 0.1  # [N m] projection boundary width
    theta_s0: float = 0.0  # [N m] initial theta_s

    def validate(self, prefix: str = "robust") -> None:
        require_positive(f"{prefix}.gamma", self.gamma)
        require_positive(f"{prefix}.eps0", self.eps0)
        check_box(prefix, self.lo, self.hi, self.delta, "theta_s0", self.theta_s0)

    def torque_bound(self) -> float:
        """S2 >= max |tau_s| = max |theta_s| (|tanh| < 1)."""
        return box_bound(self.lo, self.hi, self.delta)


class RobustLaw(LeafSystem):
    """tau_s = theta_s tanh(s / eps0) and theta_s's law, with theta_s its own state.

    Input ``s`` (n). State theta_s (1) [N m], from ``theta_s0``:
    - ``sample_period`` = 0: continuous, theta_s' = Proj(theta_s, Gs s^T tanh(s / eps0)) [N m / s];
    - ``sample_period`` h > 0: discrete, stepped every h to clip(theta_s + h Proj(...), lo - delta, hi + delta).
    Outputs ``tau_s`` (n) [N m] and ``theta_s`` (1) [N m] (the state).
    One cache entry holds tau_s and theta_s' (or theta_s_next) from one call of ``laws.kernels.robust_pass``, which
    the output and the derivatives (or the tick's update) both read: one call into Python an evaluation (or a tick).
    """

    def __init__(self, params: RobustConfig, num_joints: int, sample_period: float = 0.0):
        super().__init__()
        self.params, self.h, self.n = params, float(sample_period), num_joints
        kernels.load()
        self.s_port = self.DeclareVectorInputPort("s", num_joints)
        if self.h > 0:
            state = self.DeclareDiscreteState(BasicVector([params.theta_s0]))
            self.DeclarePeriodicDiscreteUpdateEvent(self.h, 0.0, self._step)
        else:
            self.DeclareContinuousState(BasicVector([params.theta_s0]))
            state = ContinuousStateIndex(0)
        self._law = self.DeclareCacheEntry(
            "tau_s_and_rate", ValueProducer(allocate=AbstractValue.Make(np.zeros(num_joints + 1)).Clone,
                                            calc=self._calc),
            {self.s_port.ticket(), self.all_state_ticket()})
        self.DeclareVectorOutputPort("tau_s", num_joints, self._calc_tau, prerequisites_of_calc={self._law.ticket()})
        self.DeclareStateOutputPort("theta_s", state)

    def _calc(self, context, value):
        p = self.params
        theta_s = (context.get_discrete_state(0) if self.h > 0 else context.get_continuous_state_vector()).GetAtIndex(0)
        value.set_value(kernels.robust_pass(float(theta_s), self.s_port.Eval(context), p.eps0, p.gamma, p.lo, p.hi,
                                            p.delta, self.h))

    def _calc_tau(self, context, output):
        output.SetFromVector(self._law.Eval(context)[:self.n])

    def _step(self, context, discrete_state):
        discrete_state.set_value(0, self._law.Eval(context)[self.n:])

    @classmethod
    def make(cls, *args, sample_period: float = 0.0, **kwargs) -> "RobustLaw":
        """The sampled form (h > 0), or the continuous one (``ContinuousRobustLaw``)."""
        return (cls if sample_period > 0 else ContinuousRobustLaw)(*args, sample_period=sample_period, **kwargs)


class ContinuousRobustLaw(RobustLaw):
    """``RobustLaw`` with its state's derivatives: the continuous form. (Drake asks every leaf system of a Diagram
    for its derivatives at each integrator stage; the sampled form has no such method, so that a sampled loop with
    a continuous plant does not enter Python for them.)"""

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives.get_mutable_vector().SetFromVector(self._law.Eval(context)[self.n:])
