"""The adaptive fuzzy approximator tau_d = Theta^T xi(x), eqs. (3) and (6), with projection."""


import numpy as np
from pydrake.systems.framework import BasicVector, ContinuousStateIndex

from afofc_drake.laws import kernels
from afofc_drake.laws.adaptation import check_box
from afofc_drake.laws.fuzzy import FuzzyBasis, PerJointBasis
from afofc_drake.scenario.configs import FuzzyConfig
from afofc_drake.systems.continuous_or_sampled import ContinuousOrSampled
from afofc_drake.validation import InputError


def checked_fuzzy_setup(basis: FuzzyBasis | PerJointBasis, params: FuzzyConfig, num_joints: int, theta0,
                        gain_scale) -> tuple[np.ndarray, np.ndarray]:
    """(theta0 (R n), the per-joint gains Gd c_j (n)), checked: the basis fits the joints, theta0 has R n
    entries inside its box, gain_scale has n entries."""
    params.validate()
    R, n = basis.num_rules, num_joints
    if isinstance(basis, PerJointBasis) and basis.n != n:
        raise InputError(f"fuzzy: a per-joint basis for {basis.n} joints cannot drive {n} joints")
    theta0 = np.full(R * n, params.theta0) if theta0 is None else np.asarray(theta0, dtype=float).reshape(-1)
    if theta0.size != R * n:
        raise InputError(f"fuzzy theta0 must have R n = {R * n} entries, got {theta0.size}")
    check_box("fuzzy", params.lo, params.hi, params.delta, "theta0", theta0)
    scale = np.ones(n) if gain_scale is None else np.asarray(gain_scale, dtype=float).reshape(-1)
    if scale.shape != (n,):
        raise InputError(f"fuzzy gain_scale must have {n} entries, got {scale.size}")
    return theta0, params.gamma * scale


class AdaptiveFuzzyController(ContinuousOrSampled):
    """tau_d = Theta^T xi(x) with the adaptive law Theta' = Proj(Theta, Gd xi(x) s^T).

    Inputs: ``x`` (the fuzzy input, basis.num_inputs; (q [rad], q' [rad/s]) under state feedback,
    (q, q_d' - e2_hat) under output feedback) and ``s`` (n) = phi_g0 B^T P e.
    Continuous state: Theta, R x n [N m], stored column by column (joint j's consequents
    Theta[:, j] at j * R ... j * R + R - 1), i.e. Theta flattened in Fortran order.
    With a full grid (``FuzzyBasis``) every column multiplies the same xi (R); with a
    ``PerJointBasis`` column j multiplies joint j's own xi_j (R = 25): tau_d,j = Theta[:, j]^T xi_j and
    Theta[:, j]' = Proj(Gd xi_j s_j).
    Outputs: ``tau_d`` (n) [N m], eq. (3); ``theta`` (R n) [N m], the state (no feedthrough).
    xi(x) is computed once per distinct x (the output and the derivatives of one evaluation share it).
    The arithmetic is ``laws.kernels`` (compiled); ``laws.fuzzy`` and ``laws.adaptation`` define it.
    ``gain_scale`` (n, optional) multiplies joint j's adaptation gain: Gd c_j (the joint budget factor of
    ``laws.joint_scale.budget_factor`` sets c_j = 1 / b_j).

    With ``sample_period`` h > 0 the constructor returns the sampled form instead,
    ``SampledAdaptiveFuzzyController`` (same ports): Theta is discrete, one step of the same law a tick.
    """

    def __init__(self, basis: FuzzyBasis | PerJointBasis, params: FuzzyConfig, num_joints: int = 2,
                 theta0=None, *, gain_scale=None, sample_period: float = 0.0):
        super().__init__()  # sample_period is 0 here: ContinuousOrSampled.__new__ built the sampled form otherwise
        theta0, self._gamma = checked_fuzzy_setup(basis, params, num_joints, theta0, gain_scale)
        self.basis, self.params, self.n = basis, params, num_joints
        self.x_port = self.DeclareVectorInputPort("x", basis.num_inputs)
        self.s_port = self.DeclareVectorInputPort("s", num_joints)
        self._compiled = kernels.CompiledBasis(basis)
        self._last_x, self._last_xi = None, None
        self.DeclareContinuousState(BasicVector(theta0))
        self.tau_d_port = self.DeclareVectorOutputPort(
            "tau_d", num_joints, self._calc_tau_d, prerequisites_of_calc={self.xc_ticket(), self.x_port.ticket()})
        self.theta_port = self.DeclareStateOutputPort("theta", ContinuousStateIndex(0))

    @classmethod
    def sampled_form(cls, *args, **kwargs):
        from afofc_drake.systems.sampled_adaptive_fuzzy_controller import SampledAdaptiveFuzzyController

        return SampledAdaptiveFuzzyController(*args, **kwargs)

    def xi(self, context) -> np.ndarray:
        """xi(x) at the context's input x: (1, R) for a full grid (shared by every joint), (n, R) per joint."""
        x = self.x_port.Eval(context)
        # The derivatives ask for the x the output just saw, and the loggers' publish events for the x the
        # last evaluation saw: one memo, not a Drake cache entry (a second call into Python).
        key = x.tobytes()  # exact equality, and cheaper than np.array_equal for a few entries
        if key != self._last_x:
            self._last_x, self._last_xi = key, self._compiled(x)
        return self._last_xi

    def _theta(self, context) -> np.ndarray:
        return context.get_continuous_state_vector().CopyToVector()  # a copy is writable: one kernel signature

    def theta_columns(self, context) -> np.ndarray:
        """Theta^T (n x R) [N m]: row j holds joint j's consequents (a copy of the state)."""
        return self._theta(context).reshape(self.n, self.basis.num_rules)

    def _calc_tau_d(self, context, output):
        output.SetFromVector(kernels.fuzzy_torque(self._theta(context), self.xi(context)))

    def DoCalcTimeDerivatives(self, context, derivatives):
        p = self.params
        rate = kernels.projected_rate(self._theta(context), self.s_port.Eval(context), self._gamma, self.xi(context),
                                      p.lo, p.hi, p.delta)
        derivatives.get_mutable_vector().SetFromVector(rate)
