"""The robust adaptive term tau_s = theta_s tanh(s / eps0) and its adaptive law (design page)."""


import numpy as np
from pydrake.systems.framework import BasicVector, ContinuousStateIndex

from afofc_drake.laws import kernels
from afofc_drake.scenario.configs import RobustConfig
from afofc_drake.systems.continuous_or_sampled import ContinuousOrSampled


class RobustAdaptiveTerm(ContinuousOrSampled):
    """tau_s = theta_s tanh(s / eps0), theta_s' = Proj(theta_s, Gs s^T tanh(s / eps0)).

    Input ``s`` (n) = phi_g0 B^T P e. Continuous state theta_s (1) [N m].
    Outputs ``tau_s`` (n) [N m] and ``theta_s`` (1) [N m] (state only).
    Signs as on the design page (the paper's printed minus signs are typos).
    The arithmetic is ``laws.kernels.robust_term`` (compiled); ``laws.robust`` and ``laws.adaptation`` define it.

    With ``sample_period`` h > 0 the constructor returns the sampled form instead,
    ``SampledRobustAdaptiveTerm`` (same ports): theta_s[k+1] = clip(theta_s[k] + h Proj(...), lo - delta,
    hi + delta) (``adaptation.projected_step_scalar``).
    """

    def __init__(self, params: RobustConfig, num_joints: int = 2, *, sample_period: float = 0.0):
        super().__init__()  # sample_period is 0 here: ContinuousOrSampled.__new__ built the sampled form otherwise
        params.validate()
        self.params, self.n = params, num_joints
        self.s_port = self.DeclareVectorInputPort("s", num_joints)
        self._last_key, self._last_value = None, None
        self.DeclareContinuousState(BasicVector([params.theta_s0]))
        self.tau_s_port = self.DeclareVectorOutputPort("tau_s", num_joints, self._calc_tau_s,
                                                       prerequisites_of_calc={self.xc_ticket(), self.s_port.ticket()})
        self.theta_s_port = self.DeclareStateOutputPort("theta_s", ContinuousStateIndex(0))

    @classmethod
    def sampled_form(cls, *args, **kwargs):
        from afofc_drake.systems.sampled_robust_adaptive_term import SampledRobustAdaptiveTerm

        return SampledRobustAdaptiveTerm(*args, **kwargs)

    def _torque_and_rate(self, context) -> tuple[np.ndarray, float]:
        p = self.params
        s, theta_s = self.s_port.Eval(context), context.get_continuous_state_vector()[0]
        # The derivatives ask for the (s, theta_s) the output just saw: one memo, one kernel call an evaluation.
        key = (s.tobytes(), theta_s)
        if key != self._last_key:
            self._last_key, self._last_value = key, kernels.robust_term(theta_s, s, p.eps0, p.gamma, p.lo, p.hi,
                                                                        p.delta)
        return self._last_value

    def _calc_tau_s(self, context, output):
        output.SetFromVector(self._torque_and_rate(context)[0])

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives.get_mutable_vector().SetAtIndex(0, self._torque_and_rate(context)[1])
