"""The robust adaptive term tau_s = theta_s tanh(s / eps0) and its adaptive law (design page)."""


import numpy as np
from pydrake.systems.framework import BasicVector, ContinuousStateIndex

from afofc_drake.laws import kernels
from afofc_drake.laws.adaptation import projected_step_scalar
from afofc_drake.scenario.configs import RobustConfig
from afofc_drake.systems.continuous_or_sampled import ContinuousOrSampled


class RobustAdaptiveTerm(ContinuousOrSampled):
    """tau_s = theta_s tanh(s / eps0), theta_s' = Proj(theta_s, Gs s^T tanh(s / eps0)).

    Input ``s`` (n) = phi_g0 B^T P e. Continuous state theta_s (1) [N m].
    Outputs ``tau_s`` (n) [N m] and ``theta_s`` (1) [N m] (state only).
    Signs as on the design page (the paper's printed minus signs are typos).

    With ``sample_period`` h > 0, theta_s is discrete state updated once a tick by the same law:
    theta_s[k+1] = clip(theta_s[k] + h Proj(...), lo - delta, hi + delta) (``adaptation.projected_step_scalar``).
    The arithmetic is ``laws.kernels.robust_term`` (compiled); ``laws.robust`` and ``laws.adaptation`` define it.
    """

    def __init__(self, params: RobustConfig, num_joints: int = 2, *, sample_period: float = 0.0):
        super().__init__()
        params.validate()
        self.params, self.n = params, num_joints
        self.sample_period = float(sample_period)
        self.s_port = self.DeclareVectorInputPort("s", num_joints)
        self._last_key, self._last_value = None, None
        if self.sample_period > 0:
            index = self.DeclareDiscreteState(BasicVector([params.theta_s0]))
            self.DeclarePeriodicDiscreteUpdateEvent(self.sample_period, 0.0, self._tick)
            state = {self.xd_ticket()}
        else:
            index = ContinuousStateIndex(0)
            self.DeclareContinuousState(BasicVector([params.theta_s0]))
            state = {self.xc_ticket()}
        self.tau_s_port = self.DeclareVectorOutputPort("tau_s", num_joints, self._calc_tau_s,
                                                       prerequisites_of_calc=state | {self.s_port.ticket()})
        self.theta_s_port = self.DeclareStateOutputPort("theta_s", index)

    def _theta_s(self, context) -> float:
        if self.sample_period > 0:
            return context.get_discrete_state(0)[0]
        return context.get_continuous_state_vector()[0]

    def _torque_and_rate(self, context) -> tuple[np.ndarray, float]:
        p = self.params
        s, theta_s = self.s_port.Eval(context), self._theta_s(context)
        # The derivatives ask for the (s, theta_s) the output just saw: one memo, one kernel call an evaluation.
        key = (s.tobytes(), theta_s)
        if key != self._last_key:
            self._last_key, self._last_value = key, kernels.robust_term(theta_s, s, p.eps0, p.gamma, p.lo, p.hi,
                                                                        p.delta)
        return self._last_value

    def _tick(self, context, discrete_state):
        p = self.params
        _, rate = self._torque_and_rate(context)
        stepped = projected_step_scalar(self._theta_s(context), rate, self.sample_period, p.lo, p.hi, p.delta)
        discrete_state.get_mutable_vector(0).SetAtIndex(0, stepped)

    def _calc_tau_s(self, context, output):
        output.SetFromVector(self._torque_and_rate(context)[0])

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives.get_mutable_vector().SetAtIndex(0, self._torque_and_rate(context)[1])
