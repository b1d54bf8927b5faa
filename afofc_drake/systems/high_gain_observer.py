"""High-gain observer of the tracking error, eq. (13): a Drake LinearSystem (C++), continuous or sampled."""


import dataclasses

import numpy as np
from pydrake.systems.analysis import DiscreteTimeApproximation
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import LinearSystem

from afofc_drake.laws.observer import DISCRETISATIONS, observer_matrices, tustin_system
from afofc_drake.validation import CheckContext, InputError, require_positive, require_positive_definite


@dataclasses.dataclass
class ObserverConfig:
    """The high-gain observer of the output-feedback loop (eq. 13), which every controller of that loop reads."""

    eps: float = 0.01  # [s] observer time scale; poles scale like 1/eps
    H1: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0])  # [-] diagonal of H1 (one per joint)
    H2: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0])  # [-] diagonal of H2
    # The sampled observer's step (read only with sampling.period > 0; laws.observer): "zoh", the exact
    # zero-order-hold map (at eps near the tick, close to a finite difference of the encoder's counts), or
    # "tustin", the bilinear map, whose velocity estimate does not pass the tick's alternating noise
    discretisation: str = "zoh"

    def validate(self, context: CheckContext) -> None:
        num_joints = context.num_joints
        require_positive(context.field("eps"), self.eps)
        if self.discretisation not in DISCRETISATIONS:
            raise InputError(f"{context.field('discretisation')} must be one of {DISCRETISATIONS}, got "
                             f"{self.discretisation!r}")
        for name in ("H1", "H2"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape not in ((num_joints,), (num_joints, num_joints)):
                raise InputError(f"{context.field(name)} must have {num_joints} diagonal entries (or be "
                                 f"{num_joints}x{num_joints}), got shape {value.shape}")
            require_positive_definite(context.field(name), value)

    def matrices(self, num_joints: int) -> tuple[np.ndarray, np.ndarray]:
        self.validate(CheckContext(prefix="observer", num_joints=num_joints))
        as_matrix = lambda v: np.diag(v) if np.ndim(v) == 1 else np.asarray(v, dtype=float)
        return as_matrix(np.asarray(self.H1, dtype=float)), as_matrix(np.asarray(self.H2, dtype=float))


def initial_estimate(e_hat0, num_joints: int) -> np.ndarray:
    """e_hat0 (2n) [rad, rad/s] as floats (None: zero); InputError unless it has 2 n entries."""
    x0 = np.zeros(2 * num_joints) if e_hat0 is None else np.asarray(e_hat0, dtype=float)
    if x0.shape != (2 * num_joints,):
        raise InputError(f"observer e_hat0 must have {2 * num_joints} entries, got shape {x0.shape}")
    return x0


def sampled_observer(params: ObserverConfig, num_joints: int, sample_period: float, e_hat0=None):
    """(A, B, C, D, z0): eq. (13) sampled every ``sample_period`` [s] as a discrete linear system of its state z and
    input e1, e_hat[k] = C z + D e1[k], z <- A z + B e1[k], from z0 (``e_hat0`` is e_hat[-1], default zero): for
    ``discretisation: zoh`` the exact zero-order-hold step (Drake's ``DiscreteTimeApproximation``), C = A = Ad,
    D = B = Bd, z = e_hat[k-1], z0 = e_hat0; for ``tustin`` the bilinear map (``laws.observer.tustin_system``),
    z0 = Ad e_hat0. What ``HighGainObserver`` is sampled, and what the sampled fuzzy controller folds into its one
    call."""
    n = num_joints
    H1, H2 = params.matrices(n)
    A_obs, B_obs = observer_matrices(H1, H2, params.eps)
    x0 = initial_estimate(e_hat0, n)
    if params.discretisation == "tustin":
        Ad, Bz, Cz, Bd = tustin_system(A_obs, B_obs, sample_period)
        return Ad, Bz, Cz, Bd, Ad @ x0  # z[0] = e_hat[0] - Bt e1[0] = Ad e_hat[-1] (e1[-1] = 0)
    exact = DiscreteTimeApproximation(LinearSystem(A_obs, B_obs, np.eye(2 * n), np.zeros((2 * n, n))), sample_period)
    Ad, Bd = exact.A(), exact.B()
    return Ad, Bd, Ad, Bd, x0


class HighGainObserver(Diagram):
    """Estimates e = (e1, e2) from the position error e1 = q_d - q alone, eq. (13):

        e1_hat' = e2_hat + (H1 / eps) (e1 - e1_hat)
        e2_hat' = (H2 / eps^2) (e1 - e1_hat)

    Input ``e1`` (n) [rad]. Continuous state e_hat = (e1_hat [rad], e2_hat [rad/s]) (2n), from ``e_hat0``
    (default zero). Output ``e_hat`` (2n), the state (no direct feedthrough; sampled, below).

    With ``sample_period`` h > 0 the state is discrete instead, stepped every h by the exact
    zero-order-hold discretisation of eq. (13) (Drake's ``DiscreteTimeApproximation``), Ad = exp(A h),
    Bd = int_0^h exp(A s) ds B, with the reading of this tick held over the tick that ends now:

        e_hat[k] = Ad e_hat[k-1] + Bd e1[k]

    The output is e_hat[k], through the input (direct feedthrough), and the state is e_hat[k-1] until the
    tick's update makes it e_hat[k]: the controller reads the sample, updates its estimate with it and computes
    its torque from the update, within the tick, as one at 1 kHz on hardware does (docs: the tick's order).

    With ``discretisation: tustin`` the step is the bilinear map instead (``laws.observer.tustin_system``: state
    z = e_hat - Bt e1, output e_hat[k] = z + Bt e1[k], update z <- Ad z + (Ad + I) Bt e1[k]), which starts from
    e_hat[-1] = ``e_hat0`` with e1[-1] = 0.

    Eq. (13) is linear, so the block is Drake's ``LinearSystem`` (named ``eq13`` inside): no Python runs
    while the loop is simulated.
    """

    def __init__(self, params: ObserverConfig, num_joints: int = 2, e_hat0=None, *, sample_period: float = 0.0):
        super().__init__()
        n = num_joints
        H1, H2 = params.matrices(n)
        self.n = n
        # e_hat' = A_obs e_hat + B_obs e1, eq. (13) as one linear map.
        self.A_obs, self.B_obs = observer_matrices(H1, H2, params.eps)
        self.sample_period = float(sample_period)
        if self.sample_period > 0:
            # zoh: y = e_hat[k] = Ad e_hat[k-1] + Bd e1[k], the step this tick's update takes (``sampled_observer``).
            A, B, C, D, x0 = sampled_observer(params, n, self.sample_period, e_hat0)
            self.Ad, self.Bd = A, D
            linear = LinearSystem(A, B, C, D, time_period=self.sample_period)
        else:
            x0 = initial_estimate(e_hat0, n)
            linear = LinearSystem(self.A_obs, self.B_obs, np.eye(2 * n), np.zeros((2 * n, n)))
        linear.configure_default_state(x0)
        builder = DiagramBuilder()
        builder.AddNamedSystem("eq13", linear)
        builder.ExportInput(linear.get_input_port(), "e1")
        builder.ExportOutput(linear.get_output_port(), "e_hat")
        builder.BuildInto(self)
