"""Square-wave reference through a critically damped second-order filter (Section V)."""

import dataclasses

import numpy as np
from pydrake.systems.framework import BasicVector, ContinuousStateIndex, LeafSystem

from afofc_drake.validation import InputError, require_finite, require_positive


@dataclasses.dataclass
class ReferenceParams:
    period: float = 8.0  # [s] square-wave period: offset + amplitude on [0, T/2), offset - amplitude on [T/2, T)
    amplitude: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0])  # [rad] per joint
    offset: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])  # [rad] home posture, per joint
    wn: float = 2.0  # [rad/s] natural frequency of the critically damped filter

    def validate(self, num_joints: int | None = None) -> None:
        require_positive("reference.period", self.period)
        require_positive("reference.wn", self.wn)
        require_positive("reference.amplitude", self.amplitude)
        require_finite("reference.offset", self.offset)
        if num_joints is not None:
            for name in ("amplitude", "offset"):
                size = len(getattr(self, name))
                if size != num_joints:
                    raise InputError(f"reference.{name} must have {num_joints} entries (one per joint), got {size}")


def filtered_square_wave(t, params: ReferenceParams) -> np.ndarray:
    """Closed form q_d(t) (len(t), n) [rad]: offset plus the filter's step responses summed over the jumps."""
    t = np.asarray(t, dtype=float)
    wn, half = params.wn, params.period / 2
    unit = np.zeros_like(t)
    jumps = int(np.floor(t.max() / half)) + 1 if t.size else 0
    for k in range(jumps):
        tk = k * half
        size = 1.0 if k == 0 else (-2.0 if k % 2 else 2.0)
        tau = np.maximum(t - tk, 0.0)
        unit += np.where(t >= tk, size * (1 - (1 + wn * tau) * np.exp(-wn * tau)), 0.0)
    return np.asarray(params.offset, dtype=float) + unit[:, None] * np.asarray(params.amplitude, dtype=float)


class SquareWaveReference(LeafSystem):
    """q_d'' = wn^2 (r - q_d) - 2 wn q_d', r = offset + amplitude * (+1, -1, ...) a square wave per joint.

    No inputs. Discrete state a (n) = +-amplitude [rad], flipped by a periodic event every T/2 so the
    integrator lands exactly on each jump; r = offset + a. Continuous state (q_d [rad], q_d' [rad/s])
    (2n), at rest at the offset (the home posture).
    Outputs ``q_desired`` (n) [rad], ``v_desired`` (n) [rad/s], ``x_desired`` = (q_desired,
    v_desired) (2n, the state), ``a_desired`` (n) [rad/s^2].
    """

    def __init__(self, params: ReferenceParams, num_joints: int = 2):
        super().__init__()
        params.validate(num_joints)
        self.params, self.n = params, num_joints
        n, wn = num_joints, params.wn
        offset = np.asarray(params.offset, dtype=float)
        # (q_d, q_d')' = A_ref (q_d, q_d') + B_ref r, and q_d'' is its second half.
        self.A_ref = np.block([[np.zeros((n, n)), np.eye(n)], [-wn**2 * np.eye(n), -2 * wn * np.eye(n)]])
        self.B_ref = np.vstack([np.zeros((n, n)), wn**2 * np.eye(n)])
        self.c_ref = self.B_ref @ offset  # the constant part of r
        self.DeclareContinuousState(BasicVector(np.concatenate([offset, np.zeros(n)])))
        self.DeclareDiscreteState(BasicVector(np.asarray(params.amplitude, dtype=float)))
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
        return self.A_ref @ self._x(context) + self.B_ref @ context.get_discrete_state(0).get_value() + self.c_ref

    def _accel(self, context) -> np.ndarray:
        return self._xdot(context)[self.n:]

    def _flip(self, context, discrete_state):
        discrete_state.set_value(0, -context.get_discrete_state(0).value())

    def DoCalcTimeDerivatives(self, context, derivatives):
        derivatives.get_mutable_vector().SetFromVector(self._xdot(context))
