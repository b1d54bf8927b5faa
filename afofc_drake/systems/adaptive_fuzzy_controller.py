"""The adaptive fuzzy approximator tau_d = Theta^T xi(x), eqs. (3) and (6), with projection."""


import numpy as np
from pydrake.systems.framework import BasicVector, ContinuousStateIndex

from afofc_drake.laws import kernels
from afofc_drake.laws.adaptation import check_box
from afofc_drake.laws.fuzzy import FuzzyBasis, PerJointBasis
from afofc_drake.scenario.configs import FuzzyConfig
from afofc_drake.systems.continuous_or_sampled import ContinuousOrSampled
from afofc_drake.validation import InputError


class AdaptiveFuzzyController(ContinuousOrSampled):
    """tau_d = Theta^T xi(x) with the adaptive law Theta' = Proj(Theta, Gd xi(x) s^T).

    Inputs: ``x`` (the fuzzy input, basis.num_inputs; (q [rad], q' [rad/s]) under state feedback,
    (q, q_d' - e2_hat) under output feedback) and ``s`` (n) = phi_g0 B^T P e.
    Continuous state: Theta, R x n [N m], stored column by column (joint j's consequents
    Theta[:, j] at j * R ... j * R + R - 1), i.e. Theta flattened in Fortran order.
    With a full grid (``FuzzyBasis``) every column multiplies the same xi (R); with a
    ``PerJointBasis`` column j multiplies joint j's own xi_j (R = 25): tau_d,j = Theta[:, j]^T xi_j and
    Theta[:, j]' = Proj(Gd xi_j s_j).
    With ``sample_period`` h > 0, Theta is discrete state updated once a tick by the same law and
    projection, clipped to [lo - delta, hi + delta] (``adaptation.projected_step``); tau_d is then
    held between ticks as long as x is.
    Outputs: ``tau_d`` (n) [N m], eq. (3); ``theta`` (R n) [N m], the state (no feedthrough).
    xi(x) is computed once per distinct x (the output and the derivatives of one evaluation share it).
    The arithmetic is ``laws.kernels`` (compiled); ``laws.fuzzy`` and ``laws.adaptation`` define it.
    ``gain_scale`` (n, optional) multiplies joint j's adaptation gain: Gd c_j (the joint budget factor of
    ``laws.joint_scale.budget_factor`` sets c_j = 1 / b_j).
    """

    def __init__(self, basis: FuzzyBasis | PerJointBasis, params: FuzzyConfig, num_joints: int = 2,
                 theta0=None, *, sample_period: float = 0.0, gain_scale=None):
        super().__init__()
        params.validate()
        self.basis, self.params, self.n = basis, params, num_joints
        R, n = basis.num_rules, num_joints
        if isinstance(basis, PerJointBasis) and basis.n != n:
            raise InputError(f"fuzzy: a per-joint basis for {basis.n} joints cannot drive {n} joints")
        self.x_port = self.DeclareVectorInputPort("x", basis.num_inputs)
        self.s_port = self.DeclareVectorInputPort("s", n)
        if theta0 is None:
            theta0 = np.full(R * n, params.theta0)
        theta0 = np.asarray(theta0, dtype=float).reshape(-1)
        if theta0.size != R * n:
            raise InputError(f"fuzzy theta0 must have R n = {R * n} entries, got {theta0.size}")
        check_box("fuzzy", params.lo, params.hi, params.delta, "theta0", theta0)
        self.sample_period = float(sample_period)
        # Gd per joint column: Gd c_j, with c_j = gain_scale[j] (1 when not given).
        scale = np.ones(n) if gain_scale is None else np.asarray(gain_scale, dtype=float).reshape(-1)
        if scale.shape != (n,):
            raise InputError(f"fuzzy gain_scale must have {n} entries, got {scale.size}")
        self._gamma = params.gamma * scale
        self._compiled = kernels.CompiledBasis(basis)
        self._last_x, self._last_xi = None, None
        if self.sample_period > 0:
            state_index = self.DeclareDiscreteState(BasicVector(theta0))
            self.DeclarePeriodicDiscreteUpdateEvent(self.sample_period, 0.0, self._tick)
            state_ticket = self.xd_ticket()
        else:
            self.DeclareContinuousState(BasicVector(theta0))
            state_index, state_ticket = ContinuousStateIndex(0), self.xc_ticket()
        self.tau_d_port = self.DeclareVectorOutputPort(
            "tau_d", n, self._calc_tau_d, prerequisites_of_calc={state_ticket, self.x_port.ticket()})
        self.theta_port = self.DeclareStateOutputPort("theta", state_index)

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
        if self.sample_period > 0:
            return context.get_discrete_state(0).CopyToVector()  # a copy is writable: one kernel signature
        return context.get_continuous_state_vector().CopyToVector()

    def theta_columns(self, context) -> np.ndarray:
        """Theta^T (n x R) [N m]: row j holds joint j's consequents (a copy of the state)."""
        return self._theta(context).reshape(self.n, self.basis.num_rules)

    def _projected_rate(self, context, theta) -> np.ndarray:
        p = self.params
        return kernels.projected_rate(theta, self.s_port.Eval(context), self._gamma, self.xi(context), p.lo, p.hi,
                                      p.delta)

    def _tick(self, context, discrete_state):
        p, theta = self.params, self._theta(context)
        discrete_state.set_value(0, kernels.projected_step(theta, self._projected_rate(context, theta),
                                                           self.sample_period, p.lo, p.hi, p.delta))

    def _calc_tau_d(self, context, output):
        output.SetFromVector(kernels.fuzzy_torque(self._theta(context), self.xi(context)))

    def DoCalcTimeDerivatives(self, context, derivatives):
        theta = context.get_continuous_state_vector().CopyToVector()
        derivatives.get_mutable_vector().SetFromVector(self._projected_rate(context, theta))
