"""The adaptive fuzzy approximator tau_d = Theta^T xi(x), eqs. (3) and (6), with projection."""

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder

from afofc_drake.laws.adaptation import check_box
from afofc_drake.laws.fuzzy import AdditiveBasis, FuzzyBasis, PerJointBasis
from afofc_drake.systems.fuzzy_law import FuzzyConfig, FuzzyLaw
from afofc_drake.systems.law_with_state import add_law_with_state, set_held_values
from afofc_drake.validation import CheckContext, InputError


def _checked_fuzzy_setup(basis: FuzzyBasis | PerJointBasis | AdditiveBasis, params: FuzzyConfig, num_joints: int,
                        theta0, gain_scale) -> tuple[np.ndarray, np.ndarray]:
    """(theta0 (R n), the per-joint gains Gd c_j (n)), checked: the basis fits the joints, theta0 has R n
    entries inside its box, gain_scale has n entries."""
    params.validate(CheckContext(prefix="fuzzy", num_joints=num_joints))
    R, n = basis.num_rules, num_joints
    if isinstance(basis, PerJointBasis | AdditiveBasis) and basis.n != n:
        raise InputError(f"fuzzy: a {type(basis).__name__} for {basis.n} joints cannot drive {n} joints")
    theta0 = np.full(R * n, params.theta0) if theta0 is None else np.asarray(theta0, dtype=float).reshape(-1)
    if theta0.size != R * n:
        raise InputError(f"fuzzy theta0 must have R n = {R * n} entries, got {theta0.size}")
    check_box("fuzzy", params.lo, params.hi, params.delta, "theta0", theta0)
    scale = np.ones(n) if gain_scale is None else np.asarray(gain_scale, dtype=float).reshape(-1)
    if scale.shape != (n,):
        raise InputError(f"fuzzy gain_scale must have {n} entries, got {scale.size}")
    return theta0, params.gamma * scale


class AdaptiveFuzzyController(Diagram):
    """tau_d = Theta^T xi(x) with the adaptive law Theta' = Proj(Theta, Gd xi(x) s^T).

    Inputs: ``x`` (the fuzzy input, basis.num_inputs; (q [rad], q' [rad/s]) under state feedback,
    (q, q_d' - e2_hat) under output feedback) and ``s`` (n) = phi_g0 B^T P e.
    Continuous state: Theta, R x n [N m], stored column by column (joint j's consequents
    Theta[:, j] at j * R ... j * R + R - 1), i.e. Theta flattened in Fortran order, from ``theta0``.
    With a full grid (``FuzzyBasis``) every column multiplies the same xi (R); with a
    ``PerJointBasis`` column j multiplies joint j's own xi_j (R = 25): tau_d,j = Theta[:, j]^T xi_j and
    Theta[:, j]' = Proj(Gd xi_j s_j); an ``AdditiveBasis`` is one xi (R = 25 n) shared, as a full grid.
    Outputs: ``tau_d`` (n) [N m], eq. (3); ``theta`` (R n) [N m], the state (no feedthrough).
    ``gain_scale`` (n, optional) multiplies joint j's adaptation gain: Gd c_j (the joint budget factor of
    ``laws.joint_scale.budget_factor`` sets c_j = 1 / b_j).

    With ``sample_period`` h > 0, Theta is discrete state instead, one step of the same law a tick:
    Theta[k+1] = clip(Theta[k] + h Proj(...), lo - delta, hi + delta) (``adaptation.projected_step``), the step
    taken at tick k with the x_k and s_k that tick k's torque tau_d = Theta[k]^T xi(x_k) is computed from
    (docs: the tick's order).

    Inside: ``law`` (``FuzzyLaw``, the one Python block: tau_d and Theta' (or Theta_next) in one call, so a
    derivative evaluation or a tick enters Python once), ``split`` (Demultiplexer) and ``theta_state``:
    a C++ ``Integrator`` of Theta' starting at theta0, or, sampled, a ``ZeroOrderHold`` that samples
    Theta_next at each tick and starts at theta0 once ``set_initial_values`` has run on the context
    (``make_simulator`` does it for a loop). The arithmetic is ``laws.controller_kernel`` (compiled); ``laws.fuzzy``
    and ``laws.adaptation`` define it. Drake sees ``s`` reach ``tau_d`` (one output carries both parts);
    tau_d itself reads only x and Theta.

    A loop builds this block under ``controller.fused=false``; by default its law is computed by ``ControllerLaw``
    (``controller_law``) with the robust term's and the torque's, and the block named ``fuzzy_controller`` is the
    C++ state alone (``diagrams.controllers.fuzzy``).
    """

    def __init__(self, basis: FuzzyBasis | PerJointBasis | AdditiveBasis, params: FuzzyConfig,
                 num_joints: int = 2, theta0=None, *, sample_period: float = 0.0, gain_scale=None):
        super().__init__()
        theta0, gamma = _checked_fuzzy_setup(basis, params, num_joints, theta0, gain_scale)
        self.basis, self.params, self.n, self.sample_period = basis, params, num_joints, float(sample_period)
        builder = DiagramBuilder()
        law = builder.AddNamedSystem("law", FuzzyLaw(basis, params, num_joints, gamma, self.sample_period))
        tau_d, theta, self.held_initial_values = add_law_with_state(
            builder=builder, law_output=law.get_output_port(), output_size=num_joints,
            state_input=law.GetInputPort("theta"), initial=theta0, sample_period=self.sample_period,
            state_name="theta_state")
        builder.ExportInput(law.GetInputPort("x"), "x")
        builder.ExportInput(law.GetInputPort("s"), "s")
        builder.ExportOutput(tau_d, "tau_d")
        builder.ExportOutput(theta, "theta")
        builder.BuildInto(self)

    def set_initial_values(self, root_context) -> None:
        """Theta = theta0 in ``root_context`` (a context of this block, or of a diagram holding it); only the
        sampled form needs it (a ZeroOrderHold takes its initial value from the context)."""
        set_held_values(self, self.held_initial_values, root_context)
