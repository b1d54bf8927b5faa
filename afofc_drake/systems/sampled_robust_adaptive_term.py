"""The robust adaptive term's sampled form: one call into Python a tick."""

from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Demultiplexer, ZeroOrderHold

from afofc_drake.laws import kernels
from afofc_drake.scenario.configs import RobustConfig


class RobustTick(LeafSystem):
    """The sampled robust law at one tick, ``laws.kernels.robust_tick``.

    Inputs ``s`` (n) and ``theta_s`` (1) [N m], the held theta_s. No state. Output ``tau_s_and_theta_s_next``
    (n + 1): tau_s = theta_s tanh(s / eps0) [N m] and theta_s_next = clip(theta_s + h Proj(theta_s, Gs s^T
    tanh(s / eps0)), lo - delta, hi + delta) [N m]. Its inputs are held between ticks: computed once a tick.
    """

    def __init__(self, params: RobustConfig, num_joints: int, sample_period: float):
        super().__init__()
        self.params, self.h = params, sample_period
        self.s_port = self.DeclareVectorInputPort("s", num_joints)
        self.theta_s_port = self.DeclareVectorInputPort("theta_s", 1)
        self.DeclareVectorOutputPort("tau_s_and_theta_s_next", num_joints + 1, self._calc,
                                     prerequisites_of_calc={self.s_port.ticket(), self.theta_s_port.ticket()})

    def _calc(self, context, output):
        p = self.params
        output.SetFromVector(kernels.robust_tick(float(self.theta_s_port.Eval(context)[0]), self.s_port.Eval(context),
                                                 p.eps0, p.gamma, p.lo, p.hi, p.delta, self.h))


class SampledRobustAdaptiveTerm(Diagram):
    """``RobustAdaptiveTerm`` sampled every ``sample_period`` h: the same ports, theta_s discrete.

    Input ``s`` (n). Outputs ``tau_s`` (n) [N m], held between ticks, and ``theta_s`` (1) [N m], the state.
    theta_s[k+1] = clip(theta_s[k] + h Proj(...), lo - delta, hi + delta), with s as held before the tick.
    Inside: ``tick`` (``RobustTick``, the one Python block), ``split`` (Demultiplexer) and ``theta_s_hold``
    (ZeroOrderHold), which starts at theta_s0 once ``set_initial_values`` has run on the context.
    """

    def __init__(self, params: RobustConfig, num_joints: int = 2, *, sample_period: float):
        super().__init__()
        params.validate()
        self.params, self.n, self.sample_period = params, num_joints, float(sample_period)
        builder = DiagramBuilder()
        tick = builder.AddNamedSystem("tick", RobustTick(params, num_joints, self.sample_period))
        split = builder.AddNamedSystem("split", Demultiplexer([num_joints, 1]))
        hold = builder.AddNamedSystem("theta_s_hold", ZeroOrderHold(self.sample_period, 1))
        builder.Connect(tick.get_output_port(), split.get_input_port())
        builder.Connect(split.get_output_port(1), hold.get_input_port())
        builder.Connect(hold.get_output_port(), tick.GetInputPort("theta_s"))
        builder.ExportInput(tick.GetInputPort("s"), "s")
        builder.ExportOutput(split.get_output_port(0), "tau_s")
        builder.ExportOutput(hold.get_output_port(), "theta_s")
        builder.BuildInto(self)
        self.held_initial_values = {"theta_s_hold": [params.theta_s0]}

    def set_initial_values(self, root_context) -> None:
        """theta_s = theta_s0 in ``root_context`` (a context of this block, or of a diagram holding it)."""
        for name, value in self.held_initial_values.items():
            hold = self.GetSubsystemByName(name)
            hold.SetVectorState(hold.GetMyMutableContextFromRoot(root_context), value)
