"""Square-wave reference through a critically damped second-order filter (Section V)."""

import math

import numpy as np
from pydrake.systems.analysis import DiscreteTimeApproximation
from pydrake.systems.framework import BasicVector, ContinuousStateIndex
from pydrake.systems.primitives import LinearSystem

from afofc_drake.laws.reference import filtered_square_wave
from afofc_drake.scenario.configs import ReferenceConfig
from afofc_drake.systems.continuous_or_sampled import ContinuousOrSampled
from afofc_drake.validation import require_divides


class SquareWaveReference(ContinuousOrSampled):
    """q_d'' = wn^2 (r - q_d) - 2 wn q_d', r = offset + amplitude * (+1, -1, ...) a square wave per joint.

    No inputs. Discrete state a (n) = +-amplitude [rad], flipped by a periodic event every T/2 so the
    integrator lands exactly on each jump; r = offset + a. Continuous state (q_d [rad], q_d' [rad/s])
    (2n), at rest at the offset (the home posture).
    Outputs ``q_desired`` (n) [rad], ``v_desired`` (n) [rad/s], ``x_desired`` = (q_desired,
    v_desired) (2n, the state), ``a_desired`` (n) [rad/s^2].

    With ``sample_period`` h > 0 (h must divide T/2) the state (q_d, q_d') is discrete instead: every
    h it takes the exact zero-order-hold step of the filter over the last tick, whose square-wave level
    is constant (no jump falls inside a tick), so the state is the continuous reference at every tick,
    held in between; nothing is integrated.
    """

    def __init__(self, params: ReferenceConfig, num_joints: int = 2, *, sample_period: float = 0.0):
        super().__init__()
        params.validate(num_joints)
        self.params, self.n = params, num_joints
        self.sample_period = float(sample_period)
        n, wn = num_joints, params.wn
        offset = np.asarray(params.offset, dtype=float)
        self._amplitude = np.asarray(params.amplitude, dtype=float)
        # (q_d, q_d')' = A_ref (q_d, q_d') + B_ref r, and q_d'' is its second half.
        self.A_ref = np.block([[np.zeros((n, n)), np.eye(n)], [-wn**2 * np.eye(n), -2 * wn * np.eye(n)]])
        self.B_ref = np.vstack([np.zeros((n, n)), wn**2 * np.eye(n)])
        self.c_ref = self.B_ref @ offset  # the constant part of r
        if self.sample_period > 0:
            self._declare_sampled(offset)
            return
        self.DeclareContinuousState(BasicVector(np.concatenate([offset, np.zeros(n)])))
        self.DeclareDiscreteState(BasicVector(self._amplitude))
        self.DeclarePeriodicDiscreteUpdateEvent(params.period / 2, params.period / 2, self._flip)
        state = {self.xc_ticket()}
        self.q_port = self.DeclareVectorOutputPort(
            "q_desired", n, lambda c, o: o.SetFromVector(self._x(c)[:n]), prerequisites_of_calc=state)
        self.v_port = self.DeclareVectorOutputPort(
            "v_desired", n, lambda c, o: o.SetFromVector(self._x(c)[n:]), prerequisites_of_calc=state)
        # (q_d, q_d') as one state output port: computed in C++, no Python callback per evaluation.
        self.x_port = self.DeclareStateOutputPort("x_desired", ContinuousStateIndex(0))
        self.a_port = self.DeclareVectorOutputPort(
            "a_desired", n, lambda c, o: o.SetFromVector(self._accel(c)),
            prerequisites_of_calc={self.xc_ticket(), self.xd_ticket()})

    def _declare_sampled(self, offset):
        n, h, half = self.n, self.sample_period, self.params.period / 2
        require_divides("sampling.period", h, half, "reference.period / 2")
        exact = DiscreteTimeApproximation(LinearSystem(self.A_ref, self.B_ref, np.eye(2 * n), np.zeros((2 * n, n))), h)
        self.Ad, self.Bd = exact.A(), exact.B()
        self._drive = (self.Bd @ (offset + self._amplitude), self.Bd @ (offset - self._amplitude))
        index = self.DeclareDiscreteState(BasicVector(np.concatenate([offset, np.zeros(n)])))
        # On the controller's ticks (offset 0, the same event times); the state after the update at t_k
        # is the reference at t_k, so the update at t = 0 keeps the initial state.
        self.DeclarePeriodicDiscreteUpdateEvent(h, 0.0, self._tick)
        # q_desired and v_desired (read by the loggers) are the reference at the current time, in closed
        # form; x_desired (read by the controller) is the state, the reference at the last tick, held.
        now = {self.time_ticket()}
        self.q_port = self.DeclareVectorOutputPort(
            "q_desired", n, lambda c, o: o.SetFromVector(filtered_square_wave([c.get_time()], self.params)[0]),
            prerequisites_of_calc=now)
        self.v_port = self.DeclareVectorOutputPort(
            "v_desired", n, lambda c, o: o.SetFromVector(
                filtered_square_wave([c.get_time()], self.params, derivative=True)[0]), prerequisites_of_calc=now)
        self.x_port = self.DeclareStateOutputPort("x_desired", index)
        self.a_port = self.DeclareVectorOutputPort(
            "a_desired", n, lambda c, o: o.SetFromVector(self._accel(c)),
            prerequisites_of_calc={self.xd_ticket(), self.time_ticket()})

    def _level(self, t: float) -> np.ndarray:
        """The square wave's +-amplitude on the half period containing t (the sampled form's time base)."""
        return self._amplitude if self._half_period_index(t) % 2 == 0 else -self._amplitude

    def _half_period_index(self, t: float) -> int:
        return math.floor(t / (self.params.period / 2) + 1e-9)

    def _tick(self, context, discrete_state):
        t, h = context.get_time(), self.sample_period
        if t < h / 2:
            discrete_state.set_value(0, self._x(context))
            return
        # Bd r for the level over [t - h, t), one of two vectors computed once.
        drive = self._drive[self._half_period_index(t - h / 2) % 2]
        discrete_state.set_value(0, self.Ad @ self._x(context) + drive)

    def _x(self, context) -> np.ndarray:
        if self.sample_period > 0:
            return context.get_discrete_state(0).get_value()
        return context.get_continuous_state_vector().get_value()

    def _xdot(self, context) -> np.ndarray:
        if self.sample_period > 0:
            return self.A_ref @ self._x(context) + self.B_ref @ self._level(context.get_time()) + self.c_ref
        return self.A_ref @ self._x(context) + self.B_ref @ context.get_discrete_state(0).get_value() + self.c_ref

    def _accel(self, context) -> np.ndarray:
        return self._xdot(context)[self.n:]

    def _flip(self, context, discrete_state):
        discrete_state.set_value(0, -context.get_discrete_state(0).value())

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives.get_mutable_vector().SetFromVector(self._xdot(context))
