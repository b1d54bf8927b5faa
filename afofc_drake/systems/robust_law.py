"""The robust term's arithmetic as one block: what RobustAdaptiveTerm computes in Python."""

import dataclasses

from pydrake.systems.framework import LeafSystem

from afofc_drake.laws import controller_kernel, kernel_cache
from afofc_drake.laws.adaptation import box_bound, check_box
from afofc_drake.laws.kernel_records import robust_record
from afofc_drake.validation import CheckContext, require_positive


@dataclasses.dataclass
class RobustConfig:
    """The robust term tau_s = theta_s tanh(s / eps0) and theta_s's box (eq. 16)."""

    gamma: float = 3000.0  # [-] adaptation gain Gs
    eps0: float = 0.001  # [-] width of tanh(s / eps0), same unit as s
    lo: float = -10.0  # [N m] lower bound of theta_s
    hi: float = 10.0  # [N m] upper bound of theta_s
    delta: float = 0.1  # [N m] projection boundary width
    theta_s0: float = 0.0  # [N m] initial theta_s

    def validate(self, context: CheckContext) -> None:
        prefix = context.prefix
        require_positive(f"{prefix}.gamma", self.gamma)
        require_positive(f"{prefix}.eps0", self.eps0)
        check_box(prefix, self.lo, self.hi, self.delta, "theta_s0", self.theta_s0)

    def torque_bound(self) -> float:
        """S2 >= max |tau_s| = max |theta_s| (|tanh| < 1)."""
        return box_bound(self.lo, self.hi, self.delta)


class RobustLaw(LeafSystem):
    """tau_s = theta_s tanh(s / eps0) and theta_s's law at the theta_s it is given (no state of its own).

    Inputs ``s`` (n) and ``theta_s`` (1) [N m]. Output ``tau_s_and_rate`` (n + 1): tau_s [N m], then
    - ``sample_period`` = 0: theta_s' = Proj(theta_s, Gs s^T tanh(s / eps0)) [N m / s];
    - ``sample_period`` h > 0: theta_s_next = clip(theta_s + h Proj(...), lo - delta, hi + delta) [N m].
    One output, one call into Python a derivative evaluation (or a tick): ``laws.controller_kernel.robust_pass``.
    """

    def __init__(self, params: RobustConfig, num_joints: int, sample_period: float = 0.0):
        super().__init__()
        self.params, self.h = params, float(sample_period)
        self._robust = robust_record(params.eps0, params.gamma, params.lo, params.hi, params.delta, self.h)
        kernel_cache.load(kernel_cache.warm_call(controller_kernel.robust_pass))
        self.s_port = self.DeclareVectorInputPort("s", num_joints)
        self.theta_s_port = self.DeclareVectorInputPort("theta_s", 1)
        self.DeclareVectorOutputPort("tau_s_and_rate", num_joints + 1, self._calc,
                                     prerequisites_of_calc={self.s_port.ticket(), self.theta_s_port.ticket()})

    def _calc(self, context, output):
        theta_s, s = float(self.theta_s_port.Eval(context)[0]), self.s_port.Eval(context)
        controller_kernel.robust_pass(output.get_mutable_value(), theta_s, s, self._robust)
