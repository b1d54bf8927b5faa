"""The fuzzy controller's one Python block: the fuzzy law, the robust term and the torque's assembly in one call."""

from pydrake.systems.framework import LeafSystem

from afofc_drake.laws import controller_kernel, kernel_cache
from afofc_drake.laws.fuzzy import AdditiveBasis, FuzzyBasis, PerJointBasis
from afofc_drake.laws.kernel_records import (
    Controller,
    assembly_record,
    controller_record,
    law_record,
    robust_record,
    workspace,
)
from afofc_drake.systems.fuzzy_law import FuzzyConfig
from afofc_drake.systems.robust_law import RobustConfig


def law_parameters(*, basis, fuzzy: FuzzyConfig, robust: RobustConfig, sliding, gamma, budget, limit, scale=None,
                   sample_period: float = 0.0) -> Controller:
    """The kernels' ``Controller`` record: the rule base, Theta's law (gains ``gamma``, the fuzzy box), the robust
    term's, and the torque's assembly (``sliding`` S, ``budget`` b, ``limit`` S, ``scale`` K), stepped every
    ``sample_period`` [s] (0: the rates)."""
    h = float(sample_period)
    return controller_record(basis, law_record(gamma, fuzzy.lo, fuzzy.hi, fuzzy.delta, h),
                             robust_record(robust.eps0, robust.gamma, robust.lo, robust.hi, robust.delta, h),
                             assembly_record(sliding, budget, limit, scale))


class ControllerLaw(LeafSystem):
    """What ``FuzzyLaw``, ``RobustLaw`` and the C++ blocks around them (``sliding_gain``, ``fuzzy_input``,
    ``fuzzy_budget``, ``torque_sum``, ``saturation``, ``joint_scale``) compute, in one compiled call
    (``laws.controller_kernel.controller_pass``) a derivative evaluation or a tick: eqs. (3), (6), (8), (16), (17).

    Inputs ``e`` (2n) = (e1 [rad], e2 [rad/s]) (measured, or the observer's e_hat), ``q`` (n) [rad] (measured),
    ``x_desired`` (2n) = (q_d [rad], q_d' [rad/s]), ``theta`` (R n) [N m] (Theta, column by column, as
    ``AdaptiveFuzzyController`` stores it) and ``theta_s`` (1) [N m]; no state of its own (Theta and theta_s are held
    by the C++ Integrators or ZeroOrderHolds it feeds).
    Output ``torque_and_rates`` (5 n + R n + 1), from s = S e (``sliding`` S = phi_g0 B^T P, n x 2n) and the fuzzy
    input x = (q, q_d' - e2):
    - tau = K clip(b tau_d + tau_s, -S, S) (n) [N m], ``budget`` b (n), ``limit`` S (n) [N m], ``scale`` K (n x n,
      None: the identity);
    - tau_d = Theta^T xi(x) (n) [N m], tau_s = theta_s tanh(s / eps0) (n) [N m], and x (2n) [rad, rad/s];
    - ``sample_period`` = 0: Theta' [N m / s] (R n) and theta_s' [N m / s] (1), the projected laws;
      ``sample_period`` h > 0: Theta_next and theta_s_next [N m], one projected step each, clipped to their boxes.
    ``gamma`` (n): the per-joint gains Gd c_j.
    """

    def __init__(self, *, basis: FuzzyBasis | PerJointBasis | AdditiveBasis, fuzzy: FuzzyConfig, robust: RobustConfig,
                 num_joints: int, sliding, gamma, budget, limit, scale=None, sample_period: float = 0.0):
        super().__init__()
        n = num_joints
        self.controller = law_parameters(basis=basis, fuzzy=fuzzy, robust=robust, sliding=sliding, gamma=gamma,
                                         budget=budget, limit=limit, scale=scale, sample_period=sample_period)
        assembly = self.controller.assembly
        self.sliding, self.budget, self.limit, self.scale = assembly.sliding, assembly.budget, assembly.limit, \
            assembly.scale  # S (n x 2n) [-], b (n) [-], S (n) [N m], K (n x n) [-]
        self.work = workspace(self.controller.basis, n)  # the pass's scratch buffers, written within a call
        kernel_cache.load(kernel_cache.warm_call(controller_kernel.controller_pass))
        # The compiled function of the kernel's one signature: the dispatcher's type checks of the records cost
        # more than the arithmetic of a small arm, and the arguments' types are fixed here (floats, C-contiguous
        # float64 and int64 arrays, a bool mask, ints, a bool: what ``warm_calls`` passes).
        self._pass = kernel_cache.compiled(controller_kernel.controller_pass)
        self.e_port = self.DeclareVectorInputPort("e", 2 * n)
        self.q_port = self.DeclareVectorInputPort("q", n)
        self.x_desired_port = self.DeclareVectorInputPort("x_desired", 2 * n)
        self.theta_port = self.DeclareVectorInputPort("theta", basis.num_rules * n)
        self.theta_s_port = self.DeclareVectorInputPort("theta_s", 1)
        ports = (self.e_port, self.q_port, self.x_desired_port, self.theta_port, self.theta_s_port)
        self.DeclareVectorOutputPort("torque_and_rates", n * (5 + basis.num_rules) + 1, self._calc,
                                     prerequisites_of_calc={port.ticket() for port in ports})

    def _calc(self, context, output):
        # Into the output's own buffer (a writable view of it): no array returned, no copy.
        self._pass(output.get_mutable_value(), self.e_port.Eval(context), self.q_port.Eval(context),
                   self.x_desired_port.Eval(context), self.theta_port.Eval(context), self.theta_s_port.Eval(context),
                   self.controller, self.work)
