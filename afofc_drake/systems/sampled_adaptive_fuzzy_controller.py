"""The adaptive fuzzy controller's sampled form: one call into Python a tick."""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Demultiplexer, ZeroOrderHold

from afofc_drake.laws import kernels
from afofc_drake.laws.fuzzy import FuzzyBasis, PerJointBasis
from afofc_drake.scenario.configs import FuzzyConfig
from afofc_drake.systems.adaptive_fuzzy_controller import checked_fuzzy_setup


class FuzzyTick(LeafSystem):
    """The sampled law's arithmetic at one tick, ``laws.kernels.fuzzy_tick``.

    Inputs ``x`` (the fuzzy input), ``s`` (n) and ``theta`` (R n) [N m], the held Theta. No state.
    Output ``tau_d_and_theta_next`` (n + R n): tau_d = Theta^T xi(x) [N m], eq. (3), and
    Theta_next = clip(Theta + h Proj(Theta, Gd xi(x) s^T), lo - delta, hi + delta) [N m]
    (``adaptation.projected_step``). Its inputs are held between ticks, so it is computed once a tick.
    """

    def __init__(self, basis: FuzzyBasis | PerJointBasis, params: FuzzyConfig, num_joints: int, gamma,
                 sample_period: float):
        super().__init__()
        self.params, self.h, self._gamma = params, sample_period, np.asarray(gamma, dtype=float)
        self._compiled = kernels.CompiledBasis(basis)
        self.x_port = self.DeclareVectorInputPort("x", basis.num_inputs)
        self.s_port = self.DeclareVectorInputPort("s", num_joints)
        self.theta_port = self.DeclareVectorInputPort("theta", basis.num_rules * num_joints)
        self.DeclareVectorOutputPort("tau_d_and_theta_next", num_joints * (1 + basis.num_rules), self._calc,
                                     prerequisites_of_calc={self.x_port.ticket(), self.s_port.ticket(),
                                                            self.theta_port.ticket()})

    def _calc(self, context, output):
        p = self.params
        xi = self._compiled(self.x_port.Eval(context))
        output.SetFromVector(kernels.fuzzy_tick(self.theta_port.Eval(context), self.s_port.Eval(context),
                                                self._gamma, xi, p.lo, p.hi, p.delta, self.h))


class SampledAdaptiveFuzzyController(Diagram):
    """``AdaptiveFuzzyController`` sampled every ``sample_period`` h: the same ports, Theta discrete.

    Inputs ``x``, ``s`` (n). Outputs ``tau_d`` (n) [N m], held between ticks, and ``theta`` (R n) [N m], the
    state (no feedthrough). Theta[k+1] = clip(Theta[k] + h Proj(Theta[k], Gd xi s^T), lo - delta, hi + delta),
    with x and s as they were held before the tick; after the tick tau_d = Theta[k+1]^T xi(x) at the new x.

    Inside: ``tick`` (``FuzzyTick``, the one Python block: computed once a tick, after the tick's updates),
    ``split`` (Demultiplexer: tau_d, Theta_next) and ``theta_hold`` (ZeroOrderHold: Theta, which samples
    Theta_next at the next tick). The hold starts at theta0 once ``set_initial_values`` has run on the
    context (``make_simulator`` does it for a loop; Drake's default is zero).
    """

    def __init__(self, basis: FuzzyBasis | PerJointBasis, params: FuzzyConfig, num_joints: int = 2,
                 theta0=None, *, sample_period: float, gain_scale=None):
        super().__init__()
        theta0, gamma = checked_fuzzy_setup(basis, params, num_joints, theta0, gain_scale)
        self.basis, self.params, self.n, self.sample_period = basis, params, num_joints, float(sample_period)
        size = basis.num_rules * num_joints
        builder = DiagramBuilder()
        tick = builder.AddNamedSystem("tick", FuzzyTick(basis, params, num_joints, gamma, self.sample_period))
        split = builder.AddNamedSystem("split", Demultiplexer([num_joints, size]))
        hold = builder.AddNamedSystem("theta_hold", ZeroOrderHold(self.sample_period, size))
        builder.Connect(tick.get_output_port(), split.get_input_port())
        builder.Connect(split.get_output_port(1), hold.get_input_port())
        builder.Connect(hold.get_output_port(), tick.GetInputPort("theta"))
        builder.ExportInput(tick.GetInputPort("x"), "x")
        builder.ExportInput(tick.GetInputPort("s"), "s")
        builder.ExportOutput(split.get_output_port(0), "tau_d")
        builder.ExportOutput(hold.get_output_port(), "theta")
        builder.BuildInto(self)
        self.held_initial_values = {"theta_hold": theta0}

    def set_initial_values(self, root_context) -> None:
        """Theta = theta0 in ``root_context`` (a context of this block, or of a diagram holding it)."""
        for name, value in self.held_initial_values.items():
            hold = self.GetSubsystemByName(name)
            hold.SetVectorState(hold.GetMyMutableContextFromRoot(root_context), value)
