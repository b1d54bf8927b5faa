"""Slotine and Li's adaptive controller for any arm, on its inertial-parameter regressor (a baseline)."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, ContinuousStateIndex, LeafSystem, ValueProducer

from afofc_drake.validation import InputError, require_finite, require_positive


class SlotineLiController(LeafSystem):
    """Slotine-Li adaptive control, with a regressor Y (``models.regressors.InertialRegressor``):

        e1 = q_d - q,  e2 = q_d' - q',  s = e2 + Lambda e1            (the sliding variable)
        v_r = q_d' + Lambda e1,  a_r = q_d'' + Lambda e2
        tau = Y(q, q', v_r, a_r) p_hat + K s
        p_hat' = Gamma Y^T s                                            (p: 10 inertial parameters a link)

    With V = 1/2 s^T M s + 1/2 p~^T Gamma^-1 p~ and M' - 2C skew (C the Christoffel form), V' = -s^T K s:
    s -> 0, so e -> 0. The model is the arm's kinematics; the inertial parameters are learnt, starting at
    ``p0`` (a model that may be wrong).

    Inputs ``x`` = (q [rad], q' [rad/s]) (2n), ``x_desired`` = (q_d, q_d') (2n), ``a_desired`` = q_d'' (n)
    [rad/s^2]. Continuous state p_hat (10 n). Outputs ``tau`` (n) [N m], ``p_hat`` (10 n).
    ``Lambda`` [1/s], ``K`` [N m s/rad] per joint; ``Gamma`` per parameter (10 n).

    tau and p_hat' come from one cache entry, so an evaluation of the loop (the output, then the derivatives, at
    the same context) enters Python and builds the regressor once.
    """

    def __init__(self, regressor, Lambda, K, Gamma, p0):
        super().__init__()
        n = regressor.n
        self.regressor = regressor
        self.Lambda = require_positive("slotine_li.Lambda", Lambda).reshape(-1)
        self.K = require_positive("slotine_li.K", K).reshape(-1)
        self.Gamma = require_positive("slotine_li.gamma", Gamma).reshape(-1)
        p0 = require_finite("slotine_li initial parameters", p0).reshape(-1)
        for name, value, size in (("Lambda", self.Lambda, n), ("K", self.K, n), ("gamma", self.Gamma, 10 * n),
                                  ("p0", p0, 10 * n)):
            if value.size != size:
                raise InputError(f"slotine_li.{name} must have {size} entries, got {value.size}")
        self.n = n
        self.x_port = self.DeclareVectorInputPort("x", 2 * n)
        self.x_desired_port = self.DeclareVectorInputPort("x_desired", 2 * n)
        self.a_desired_port = self.DeclareVectorInputPort("a_desired", n)
        self.DeclareContinuousState(BasicVector(p0))
        self._law = self.DeclareCacheEntry(
            "tau_and_rate", ValueProducer(allocate=AbstractValue.Make(np.zeros(11 * n)).Clone, calc=self._calc_law),
            {self.all_input_ports_ticket(), self.all_state_ticket()})
        self.DeclareVectorOutputPort("tau", n, self._calc_tau,
                                     prerequisites_of_calc={self._law.ticket()})
        self.DeclareStateOutputPort("p_hat", ContinuousStateIndex(0))

    def _terms(self, context):
        n = self.n
        x, xd = self.x_port.Eval(context), self.x_desired_port.Eval(context)
        q, v = x[:n], x[n:]
        e1, e2 = xd[:n] - q, xd[n:] - v
        s = e2 + self.Lambda * e1
        Y = self.regressor(q, v, xd[n:] + self.Lambda * e1, self.a_desired_port.Eval(context) + self.Lambda * e2)
        return Y, s

    def _calc_law(self, context, value):
        """(tau (n), p_hat' (10 n)) at this context, in one pass."""
        Y, s = self._terms(context)
        value.set_value(np.concatenate([Y @ context.get_continuous_state_vector().get_value() + self.K * s,
                                        self.Gamma * (Y.T @ s)]))

    def _calc_tau(self, context, output):
        output.SetFromVector(self._law.Eval(context)[:self.n])

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives.get_mutable_vector().SetFromVector(self._law.Eval(context)[self.n:])
