"""The fuzzy controller's one Python block: the fuzzy law, the robust term and the torque's assembly in one call."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from afofc_drake.laws import controller_kernel, kernel_cache, kernels
from afofc_drake.laws.fuzzy import AdditiveBasis, FuzzyBasis, PerJointBasis
from afofc_drake.systems.fuzzy_law import FuzzyConfig
from afofc_drake.systems.robust_law import RobustConfig


class ControllerLaw(LeafSystem):
    """What ``FuzzyLaw``, ``RobustLaw`` and the C++ blocks between them and the plant compute, in one compiled call
    (``laws.controller_kernel.controller_pass``) a derivative evaluation or a tick: eqs. (3), (6), (16), (17).

    Inputs ``x`` (the fuzzy input, basis.num_inputs), ``s`` (n) = phi_g0 B^T P e, ``theta`` (R n) [N m] (Theta,
    column by column, as ``AdaptiveFuzzyController`` stores it) and ``theta_s`` (1) [N m]; no state of its own
    (Theta and theta_s are held by the C++ Integrators or ZeroOrderHolds it feeds).
    Output ``torque_and_rates`` (3 n + R n + 1):
    - tau = K clip(b tau_d + tau_s, -S, S) (n) [N m], ``budget`` b (n), ``limit`` S (n) [N m], ``scale`` K (n x n,
      None: the identity);
    - tau_d = Theta^T xi(x) (n) [N m] and tau_s = theta_s tanh(s / eps0) (n) [N m];
    - ``sample_period`` = 0: Theta' [N m / s] (R n) and theta_s' [N m / s] (1), the projected laws;
      ``sample_period`` h > 0: Theta_next and theta_s_next [N m], one projected step each, clipped to their boxes.
    ``gamma`` (n): the per-joint gains Gd c_j.
    """

    def __init__(self, *, basis: FuzzyBasis | PerJointBasis | AdditiveBasis, fuzzy: FuzzyConfig, robust: RobustConfig,
                 num_joints: int, gamma, budget, limit, scale=None, sample_period: float = 0.0):
        super().__init__()
        n, h = num_joints, float(sample_period)
        self.budget, self.limit = np.asarray(budget, dtype=float), np.asarray(limit, dtype=float)  # b (n), S (n) [N m]
        self.scale = np.eye(n) if scale is None else np.asarray(scale, dtype=float)  # K (n x n) [-]
        scaled = scale is not None
        self._constants = (np.asarray(gamma, dtype=float), float(fuzzy.lo), float(fuzzy.hi), float(fuzzy.delta), h)
        self._robust = (float(robust.eps0), float(robust.gamma), float(robust.lo), float(robust.hi), float(robust.delta),
                        self.budget, self.limit, self.scale, scaled)
        self._basis = kernels.CompiledBasis(basis).arguments
        kernel_cache.load(controller_kernel.warm_call())
        self.x_port = self.DeclareVectorInputPort("x", basis.num_inputs)
        self.s_port = self.DeclareVectorInputPort("s", n)
        self.theta_port = self.DeclareVectorInputPort("theta", basis.num_rules * n)
        self.theta_s_port = self.DeclareVectorInputPort("theta_s", 1)
        self.DeclareVectorOutputPort("torque_and_rates", n * (3 + basis.num_rules) + 1, self._calc,
                                     prerequisites_of_calc={self.x_port.ticket(), self.s_port.ticket(),
                                                            self.theta_port.ticket(), self.theta_s_port.ticket()})

    def _calc(self, context, output):
        output.SetFromVector(controller_kernel.controller_pass(
            self.x_port.Eval(context), *self._basis, self.theta_port.Eval(context), self.s_port.Eval(context),
            *self._constants, self.theta_s_port.Eval(context), *self._robust))
