"""The robust adaptive term tau_s = theta_s tanh(s / eps0) and its adaptive law (design page)."""

from pydrake.systems.framework import Diagram, DiagramBuilder

from afofc_drake.systems.law_with_state import add_law_with_state, set_held_values
from afofc_drake.systems.robust_law import RobustConfig, RobustLaw
from afofc_drake.validation import CheckContext


class RobustAdaptiveTerm(Diagram):
    """tau_s = theta_s tanh(s / eps0), theta_s' = Proj(theta_s, Gs s^T tanh(s / eps0)).

    Input ``s`` (n) = phi_g0 B^T P e. Continuous state theta_s (1) [N m], from theta_s0.
    Outputs ``tau_s`` (n) [N m] and ``theta_s`` (1) [N m] (state only).
    Signs as on the design page (the paper's printed minus signs are typos).

    With ``sample_period`` h > 0, theta_s is discrete state instead:
    theta_s[k+1] = clip(theta_s[k] + h Proj(...), lo - delta, hi + delta) (``adaptation.projected_step_scalar``).

    Inside: ``law`` (``RobustLaw``, the one Python block, compiled in ``laws.controller_kernel``; ``laws.robust`` and
    ``laws.adaptation`` define it), ``split`` (Demultiplexer) and ``theta_s_state``: a C++ ``Integrator``, or,
    sampled, a ``ZeroOrderHold`` that starts at theta_s0 once ``set_initial_values`` has run on the context.

    A loop builds this block under ``controller.fused=false``; by default ``ControllerLaw`` (``controller_law``)
    computes its law, and the block named ``robust_term`` is the C++ state alone (``diagrams.controllers.fuzzy``).
    """

    def __init__(self, params: RobustConfig, num_joints: int = 2, *, sample_period: float = 0.0):
        super().__init__()
        params.validate(CheckContext(prefix="robust"))
        self.params, self.n, self.sample_period = params, num_joints, float(sample_period)
        builder = DiagramBuilder()
        law = builder.AddNamedSystem("law", RobustLaw(params, num_joints, self.sample_period))
        tau_s, theta_s, self.held_initial_values = add_law_with_state(
            builder=builder, law_output=law.get_output_port(), output_size=num_joints,
            state_input=law.GetInputPort("theta_s"), initial=[params.theta_s0], sample_period=self.sample_period,
            state_name="theta_s_state")
        builder.ExportInput(law.GetInputPort("s"), "s")
        builder.ExportOutput(tau_s, "tau_s")
        builder.ExportOutput(theta_s, "theta_s")
        builder.BuildInto(self)

    def set_initial_values(self, root_context) -> None:
        """theta_s = theta_s0 in ``root_context``; only the sampled form needs it (see AdaptiveFuzzyController)."""
        set_held_values(self, self.held_initial_values, root_context)
