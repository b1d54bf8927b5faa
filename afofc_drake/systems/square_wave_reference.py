"""Square-wave reference through a critically damped second-order filter (Section V), from Drake primitives; its
config is ``diagrams.references.SquareWave``."""

import numpy as np
from pydrake.systems.analysis import DiscreteTimeApproximation
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import AffineSystem, LinearSystem, MatrixGain

from afofc_drake.validation import CheckContext, require_divides


class SquareWaveReference(Diagram):
    """q_d'' = wn^2 (r - q_d) - 2 wn q_d', r = offset + amplitude * (+1, -1, ...) a square wave per joint.

    No inputs. Outputs ``q_desired`` (n) [rad], ``v_desired`` (n) [rad/s], ``x_desired`` = (q_desired,
    v_desired) (2n), ``a_desired`` (n) [rad/s^2]. Continuous state (q_d [rad], q_d' [rad/s]) (2n), at rest at
    the offset (the home posture).

    Inside, all C++ (no Python while simulating):
    ``square_wave``  a discrete AffineSystem updated every T/2 from t = 0, so the integrator lands on each
                     jump: state (a_k, a_k+1, a_k+2) (3n) [rad], the level of half period k and the next two,
                     shifted each update (a_k+3 = -a_k+2); output r = offset + a_k [rad].
    ``filter``       a LinearSystem, input r, state (q_d, q_d'), output (q_d, q_d', q_d'') (3n);
    ``x_desired``, ``q_desired``, ``v_desired``, ``a_desired``: MatrixGains picking the output's parts.

    With ``sample_period`` h > 0 (h must divide T/2) the filter is discrete instead: every h it takes the
    exact zero-order-hold step over the last tick, whose level is constant (no jump falls inside a tick),
    so its state is the continuous reference at every tick, held in between; nothing is integrated.
    ``x_desired`` and ``a_desired`` (read by the controller) are then the held reference; ``q_desired`` and
    ``v_desired`` (read by the loggers, which publish before the tick's updates) are the step the filter takes at
    this tick, Ad x_d[k-1] + Bd r: the continuous reference at the tick itself.
    With ``read_before_update`` as well (for a discrete plant, which reads its input before the tick's updates),
    ``x_desired`` and ``a_desired`` give this tick's reference already before the tick: the filter's output is
    the step it takes now, x_d[k] = Ad x_d[k-1] + Bd r (through the level: direct feedthrough), so a controller
    feeding a discrete plant reads x_d(t_k) at t_k. At a jump tick ``a_desired`` is then the left limit.
    The level before t = 0 is +amplitude for the continuous filter (its derivatives at t = 0 see the first
    level, the jump's right limit) and 0 for the sampled one (its first tick keeps the rest state).
    """

    def __init__(self, params, num_joints: int = 2, *, sample_period: float = 0.0,
                 read_before_update: bool = False):
        super().__init__()
        params.validate(CheckContext(prefix="reference", num_joints=num_joints))
        self.params, self.n = params, num_joints
        self.sample_period = h = float(sample_period)
        n, wn, half = num_joints, params.wn, params.period / 2
        offset = np.asarray(params.offset, dtype=float)
        amplitude = np.asarray(params.amplitude, dtype=float)
        identity, zero = np.eye(n), np.zeros((n, n))
        # (q_d, q_d')' = A_ref (q_d, q_d') + B_ref r, and q_d'' is its second half.
        self.A_ref = np.block([[zero, identity], [-wn**2 * identity, -2 * wn * identity]])
        self.B_ref = np.vstack([zero, wn**2 * identity])

        builder = DiagramBuilder()
        shift = np.block([[zero, identity, zero], [zero, zero, identity], [zero, zero, -identity]])
        square_wave = builder.AddNamedSystem("square_wave", AffineSystem(
            A=shift, B=np.zeros((3 * n, 0)), f0=np.zeros(3 * n), C=np.hstack([identity, zero, zero]),
            D=np.zeros((n, 0)), y0=offset, time_period=half))
        before_zero = np.zeros(n) if h > 0 else amplitude
        square_wave.configure_default_state(np.concatenate([before_zero, amplitude, -amplitude]))

        C = np.vstack([np.eye(2 * n), self.A_ref[n:]])  # (q_d, q_d', q_d'' - wn^2 r)
        D = np.vstack([np.zeros((2 * n, n)), wn**2 * identity])
        logged = 0  # where the loggers' (q_d, q_d') start in the filter's output
        if h > 0:
            require_divides("sampling.period", h, half, "reference.period / 2")
            exact = DiscreteTimeApproximation(LinearSystem(self.A_ref, self.B_ref, np.eye(2 * n), np.zeros((2 * n, n))),
                                              h)
            self.Ad, self.Bd = exact.A(), exact.B()
            if read_before_update:  # y = C x_d[k] + D r, x_d[k] = Ad x_d[k-1] + Bd r
                C, D = C @ self.Ad, C @ self.Bd + D
            else:  # the loggers' rows: x_d[k] = Ad x_d[k-1] + Bd r, appended
                C, D, logged = np.vstack([C, self.Ad]), np.vstack([D, self.Bd]), 3 * n
            linear = LinearSystem(self.Ad, self.Bd, C, D, time_period=h)
        else:
            linear = LinearSystem(self.A_ref, self.B_ref, C, D)
        linear.configure_default_state(np.concatenate([offset, np.zeros(n)]))
        filter_ = builder.AddNamedSystem("filter", linear)
        builder.Connect(square_wave.get_output_port(), filter_.get_input_port())

        def pick(name, first, size):
            selector = np.zeros((size, filter_.get_output_port().size()))
            selector[:, first:first + size] = np.eye(size)
            gain = builder.AddNamedSystem(name, MatrixGain(selector))
            builder.Connect(filter_.get_output_port(), gain.get_input_port())
            return gain.get_output_port()

        ports = {"x_desired": pick("x_desired", 0, 2 * n), "a_desired": pick("a_desired", 2 * n, n),
                 "q_desired": pick("q_desired", logged, n), "v_desired": pick("v_desired", logged + n, n)}
        for name in ("q_desired", "v_desired", "x_desired", "a_desired"):
            builder.ExportOutput(ports[name], name)
        builder.BuildInto(self)
