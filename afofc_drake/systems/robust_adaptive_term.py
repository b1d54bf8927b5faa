"""The robust adaptive term tau_s = theta_s tanh(s / eps0) and its adaptive law (design page)."""

from pydrake.systems.framework import Diagram, DiagramBuilder

from afofc_drake.systems.robust_law import RobustConfig, RobustLaw


class RobustAdaptiveTerm(Diagram):
    """tau_s = theta_s tanh(s / eps0), theta_s' = Proj(theta_s, Gs s^T tanh(s / eps0)).

    Input ``s`` (n) = phi_g0 B^T P e. Continuous state theta_s (1) [N m], from theta_s0.
    Outputs ``tau_s`` (n) [N m] and ``theta_s`` (1) [N m] (state only).
    Signs as on the design page (the paper's printed minus signs are typos).

    With ``sample_period`` h > 0, theta_s is discrete state instead:
    theta_s[k+1] = clip(theta_s[k] + h Proj(...), lo - delta, hi + delta) (``adaptation.projected_step_scalar``).

    Inside: ``law`` (``RobustLaw``, the one Python block, which holds theta_s as its own state; compiled by
    ``laws.kernels``; ``laws.robust`` and ``laws.adaptation`` define it).
    """

    def __init__(self, params: RobustConfig, num_joints: int = 2, *, sample_period: float = 0.0):
        super().__init__()
        params.validate()
        self.params, self.n, self.sample_period = params, num_joints, float(sample_period)
        builder = DiagramBuilder()
        law = builder.AddNamedSystem("law", RobustLaw.make(params, num_joints, sample_period=self.sample_period))
        builder.ExportInput(law.GetInputPort("s"), "s")
        builder.ExportOutput(law.GetOutputPort("tau_s"), "tau_s")
        builder.ExportOutput(law.GetOutputPort("theta_s"), "theta_s")
        builder.BuildInto(self)
