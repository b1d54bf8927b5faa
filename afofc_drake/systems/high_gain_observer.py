"""High-gain observer of the tracking error, eq. (13)."""


import numpy as np
from pydrake.systems.analysis import DiscreteTimeApproximation
from pydrake.systems.framework import BasicVector, ContinuousStateIndex
from pydrake.systems.primitives import LinearSystem

from afofc_drake.scenario.configs import ObserverConfig
from afofc_drake.systems.continuous_or_sampled import ContinuousOrSampled
from afofc_drake.validation import InputError


class HighGainObserver(ContinuousOrSampled):
    """Estimates e = (e1, e2) from the position error e1 = q_d - q alone, eq. (13):

        e1_hat' = e2_hat + (H1 / eps) (e1 - e1_hat)
        e2_hat' = (H2 / eps^2) (e1 - e1_hat)

    Input ``e1`` (n) [rad]. Continuous state e_hat = (e1_hat [rad], e2_hat [rad/s]) (2n).
    Output ``e_hat`` (2n), a function of the state only (no direct feedthrough).

    With ``sample_period`` h > 0 the state is discrete instead, updated every h by the exact
    zero-order-hold discretisation of eq. (13) (Drake's ``DiscreteTimeApproximation``):
    e_hat[k+1] = Ad e_hat[k] + Bd e1[k], Ad = exp(A h), Bd = int_0^h exp(A s) ds B.
    """

    def __init__(self, params: ObserverConfig, num_joints: int = 2, e_hat0=None, *, sample_period: float = 0.0):
        super().__init__()
        n = num_joints
        H1, H2 = params.matrices(n)
        self.n = n
        # e_hat' = A_obs e_hat + B_obs e1, the same eq. (13) as one affine map (one matmul per call).
        self.A_obs = np.block([[-H1 / params.eps, np.eye(n)], [-H2 / params.eps**2, np.zeros((n, n))]])
        self.B_obs = np.vstack([H1 / params.eps, H2 / params.eps**2])
        self.e1_port = self.DeclareVectorInputPort("e1", n)
        x0 = np.zeros(2 * n) if e_hat0 is None else np.asarray(e_hat0, dtype=float)
        if x0.shape != (2 * n,):
            raise InputError(f"observer e_hat0 must have {2 * n} entries, got shape {x0.shape}")
        self.sample_period = float(sample_period)
        if self.sample_period > 0:
            exact = DiscreteTimeApproximation(LinearSystem(self.A_obs, self.B_obs, np.eye(2 * n), np.zeros((2 * n, n))),
                                              self.sample_period)
            self.Ad, self.Bd = exact.A(), exact.B()
            index = self.DeclareDiscreteState(BasicVector(x0))
            self.DeclarePeriodicDiscreteUpdateEvent(self.sample_period, 0.0, self._tick)
            self.e_hat_port = self.DeclareStateOutputPort("e_hat", index)
            return
        self.DeclareContinuousState(BasicVector(x0))
        # A state output port: no direct feedthrough, and computed in C++ (no Python callback).
        self.e_hat_port = self.DeclareStateOutputPort("e_hat", ContinuousStateIndex(0))

    def _tick(self, context, discrete_state):
        x = context.get_discrete_state(0).get_value()
        discrete_state.set_value(0, self.Ad @ x + self.Bd @ self.e1_port.Eval(context))

    def DoCalcTimeDerivatives(self, context, derivatives):
        x = context.get_continuous_state_vector().get_value()
        derivatives.get_mutable_vector().SetFromVector(self.A_obs @ x + self.B_obs @ self.e1_port.Eval(context))
