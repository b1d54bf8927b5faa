"""Slotine and Li's adaptive controller for the planar two-link arm (a baseline for the fuzzy controller)."""

from pydrake.systems.framework import BasicVector, ContinuousStateIndex, LeafSystem

from afofc_drake.models.regressors import two_link_regressor
from afofc_drake.models.two_link import TwoLinkArm
from afofc_drake.validation import InputError, require_positive


class SlotineLiController(LeafSystem):
    """Slotine-Li adaptive control with the two-link regressor (``afofc_drake.models.regressors``):

        e1 = q_d - q,  e2 = q_d' - q',  s = e2 + Lambda e1            (the sliding variable)
        v_r = q_d' + Lambda e1,  a_r = q_d'' + Lambda e2
        tau = Y(q, q', v_r, a_r) p_hat + K s
        p_hat' = Gamma Y^T s                                            (p = (m1, m2) [kg])

    With V = 1/2 s^T M s + 1/2 p~^T Gamma^-1 p~ and M' - 2C skew, V' = -s^T K s: s -> 0, so e -> 0.
    The model is the arm's kinematics (l1, l2, vertical, g); the masses are learnt, starting at
    ``p0`` (a model that may be wrong).

    Inputs ``x`` = (q [rad], q' [rad/s]) (4), ``x_desired`` = (q_d, q_d') (4), ``a_desired`` = q_d''
    (2) [rad/s^2]. Continuous state p_hat (2) [kg]. Outputs ``tau`` (2) [N m], ``p_hat`` (2) [kg].
    """

    def __init__(self, arm: TwoLinkArm, Lambda, K, Gamma, p0):
        super().__init__()
        self.arm = arm
        self.Lambda = require_positive("slotine_li.Lambda", Lambda).reshape(-1)
        self.K = require_positive("slotine_li.K", K).reshape(-1)
        self.Gamma = require_positive("slotine_li.gamma", Gamma).reshape(-1)
        p0 = require_positive("slotine_li initial masses", p0).reshape(-1)
        for name, value, size in (("Lambda", self.Lambda, 2), ("K", self.K, 2), ("gamma", self.Gamma, 2), ("p0", p0, 2)):
            if value.size != size:
                raise InputError(f"slotine_li.{name} must have {size} entries, got {value.size}")
        self.x_port = self.DeclareVectorInputPort("x", 4)
        self.x_desired_port = self.DeclareVectorInputPort("x_desired", 4)
        self.a_desired_port = self.DeclareVectorInputPort("a_desired", 2)
        self.DeclareContinuousState(BasicVector(p0))
        self.DeclareVectorOutputPort("tau", 2, self._calc_tau)
        self.DeclareStateOutputPort("p_hat", ContinuousStateIndex(0))

    def _terms(self, context):
        x, xd = self.x_port.Eval(context), self.x_desired_port.Eval(context)
        q, v = x[:2], x[2:]
        e1, e2 = xd[:2] - q, xd[2:] - v
        s = e2 + self.Lambda * e1
        Y = two_link_regressor(self.arm, q, v, xd[2:] + self.Lambda * e1,
                               self.a_desired_port.Eval(context) + self.Lambda * e2)
        return Y, s

    def _calc_tau(self, context, output):
        Y, s = self._terms(context)
        output.SetFromVector(Y @ context.get_continuous_state_vector().get_value() + self.K * s)

    def DoCalcTimeDerivatives(self, context, derivatives):
        Y, s = self._terms(context)
        derivatives.get_mutable_vector().SetFromVector(self.Gamma * (Y.T @ s))
