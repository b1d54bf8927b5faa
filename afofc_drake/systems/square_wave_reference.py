"""Square-wave reference through a critically damped second-order filter (Section V)."""

import dataclasses

import numpy as np
from pydrake.systems.framework import BasicVector, ContinuousStateIndex, LeafSystem

from afofc_drake.validation import require_positive


@dataclasses.dataclass
class ReferenceParams:
    period: float = 8.0  # [s] square-wave period: +amplitude on [0, T/2), -amplitude on [T/2, T)
    amplitude: float = 1.0  # [rad] square-wave amplitude
    wn: float = 2.0  # [rad/s] natural frequency of the critically damped filter

    def validate(self) -> None:
        for name in ("period", "amplitude", "wn"):
            require_positive(f"reference.{name}", getattr(self, name))


def filtered_square_wave(t, params: ReferenceParams) -> np.ndarray:
    """Closed form q_d(t) [rad]: the filter's step responses summed over the square wave's jumps."""
    t = np.asarray(t, dtype=float)
    wn, A, half = params.wn, params.amplitude, params.period / 2
    out = np.zeros_like(t)
    jumps = int(np.floor(t.max() / half)) + 1 if t.size else 0
    for k in range(jumps):
        tk = k * half
        size = A if k == 0 else (-2 * A if k % 2 else 2 * A)
        tau = np.maximum(t - tk, 0.0)
        out += np.where(t >= tk, size * (1 - (1 + wn * tau) * np.exp(-wn * tau)), 0.0)
    return out


class SquareWaveReference(LeafSystem):
    """q_d'' = wn^2 (r - q_d) - 2 wn q_d', r a square wave (the same on every joint).

    No inputs. Discrete state r (n) [rad], flipped by a periodic event every T/2 so the integrator
    lands exactly on each jump. Continuous state (q_d [rad], q_d' [rad/s]) (2n), at rest at 0.
    Outputs ``q_desired`` (n) [rad], ``v_desired`` (n) [rad/s], ``x_desired`` = (q_desired,
    v_desired) (2n, the state), ``a_desired`` (n) [rad/s^2].
    """

    def __init__(self, params: ReferenceParams, num_joints: int = 2):
        super().__init__()
        params.validate()
        self.params, self.n = params, num_joints
        n, wn = num_joints, params.wn
        # (q_d, q_d')' = A_ref (q_d, q_d') + B_ref r, and q_d'' is its second half.
        self.A_ref = np.block([[np.zeros((n, n)), np.eye(n)], [-wn**2 * np.eye(n), -2 * wn * np.eye(n)]])
        self.B_ref = np.vstack([np.zeros((n, n)), wn**2 * np.eye(n)])
        self.DeclareContinuousState(2 * num_joints)
        self.DeclareDiscreteState(BasicVector(np.full(num_joints, params.amplitude)))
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

    def _x(self, context) -> np.ndarray:
        return context.get_continuous_state_vector().get_value()

    def _xdot(self, context) -> np.ndarray:
        return self.A_ref @ self._x(context) + self.B_ref @ context.get_discrete_state(0).get_value()

    def _accel(self, context) -> np.ndarray:
        return self._xdot(context)[self.n:]

    def _flip(self, context, discrete_state):
        discrete_state.set_value(0, -context.get_discrete_state(0).value())

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives.get_mutable_vector().SetFromVector(self._xdot(context))
