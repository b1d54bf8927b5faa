"""The closed loop written again as one numpy right-hand side, integrated by scipy's solve_ivp.

An independent second computation of what the Drake diagram does, for the fidelity tests and
the speed benchmark: plant from the closed form (not MultibodyPlant), P from
scipy.linalg.solve_continuous_lyapunov (not Drake's solver), the reference filter integrated
with the other states and restarted at every square-wave jump. It reuses only the fuzzy basis
and the projection, which are tested on their own. Needs scipy (the `test` extra).
"""

from __future__ import annotations

import numpy as np

from afofc_drake.laws.adaptation import project
from afofc_drake.laws.fuzzy import paper_basis
from afofc_drake.models import TwoLinkArm
from afofc_drake.scenario import Scenario, check_scenario


def _sliding_gain(scenario: Scenario) -> np.ndarray:
    from scipy.linalg import solve_continuous_lyapunov

    g = scenario.controller.gains
    n = scenario.num_joints
    KP, KD = np.diag(g.KP), np.diag(g.KD)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-KP, -KD]])
    P = solve_continuous_lyapunov(A.T, -np.diag(g.Q))  # A^T P + P A = -Q
    return g.phi_g0 * P[n:, :]  # B^T P


def make_rhs(scenario: Scenario):
    """(rhs(t, y, r), y0, layout): y = [q, v, q_d, v_d, (e_hat if output feedback), Theta, theta_s]."""
    scenario = check_scenario(scenario)
    if scenario.disturbance.kind != "none" or not scenario.encoder.ideal:
        raise ValueError("the independent loop covers the disturbance-free, ideal-encoder scenarios")
    if not isinstance(scenario.plant, TwoLinkArm) or scenario.controller.fuzzy.rule_base != "full" \
            or scenario.controller.joint_scale.source != "none" or scenario.actuation.limit != "none":
        raise ValueError("the independent loop covers the paper's structure: a TwoLinkArm plant in closed form, "
                         "the full rule grid, no joint scale, no actuator limit")
    n, arm = scenario.num_joints, scenario.plant
    home = scenario.home
    basis = paper_basis(n, home)
    R = basis.num_rules
    K = _sliding_gain(scenario)
    fz, rb, ob, wn = scenario.controller.fuzzy, scenario.controller.robust, scenario.observer, scenario.reference.wn
    S = fz.torque_bound() + rb.torque_bound()
    output = scenario.feedback == "output"
    H1, H2 = ob.matrices(n)
    sizes = {"q": n, "v": n, "q_d": n, "v_d": n, "e_hat": 2 * n if output else 0, "theta": R * n, "theta_s": 1}
    layout, start = {}, 0
    for key, size in sizes.items():
        layout[key] = slice(start, start + size)
        start += size

    def rhs(t, y, r):
        q, v, qd, vd = y[layout["q"]], y[layout["v"]], y[layout["q_d"]], y[layout["v_d"]]
        theta, theta_s = y[layout["theta"]], y[layout["theta_s"]][0]
        e1 = qd - q
        if output:
            e = y[layout["e_hat"]]
            e_hat_dot = np.concatenate([e[n:] + H1 @ (e1 - e[:n]) / ob.eps, H2 @ (e1 - e[:n]) / ob.eps**2])
        else:
            e = np.concatenate([e1, vd - v])
        s = K @ e
        xi = basis(np.concatenate([q, vd - e[n:]]))
        tau_d = theta.reshape(n, R) @ xi  # Theta stored column by column, as in the LeafSystem
        tanh = np.tanh(s / rb.eps0)
        tau = np.clip(tau_d + theta_s * tanh, -S, S)
        qdd = arm.forward_dynamics(q, v, tau)
        ad = wn**2 * (r - qd) - 2 * wn * vd
        theta_dot = project(theta, fz.gamma * np.outer(s, xi).reshape(-1), fz.lo, fz.hi, fz.delta)
        theta_s_dot = project(np.array([theta_s]), np.array([rb.gamma * s @ tanh]), rb.lo, rb.hi, rb.delta)
        parts = [v, qdd, vd, ad] + ([e_hat_dot] if output else []) + [theta_dot, theta_s_dot]
        return np.concatenate(parts)

    y0 = np.zeros(start)
    y0[layout["q"]] = y0[layout["q_d"]] = home  # plant and reference start at rest at the home posture
    y0[layout["theta"]] = fz.theta0
    y0[layout["theta_s"]] = rb.theta_s0
    return rhs, y0, layout


def simulate_scipy(scenario: Scenario, t_eval: np.ndarray, rtol: float = 1e-10, atol: float = 1e-10,
                   method: str = "DOP853") -> tuple[np.ndarray, dict]:
    """q(t) at ``t_eval`` (len(t_eval), n) and the layout-indexed final state. Restarts at each jump."""
    from scipy.integrate import solve_ivp

    rhs, y, layout = make_rhs(scenario)
    ref = scenario.reference
    half = ref.period / 2
    n = scenario.num_joints
    q_out = np.full((len(t_eval), n), np.nan)
    t0, k, nfev = 0.0, 0, 0
    while t0 < scenario.duration:
        t1 = min((k + 1) * half, scenario.duration)
        r = np.asarray(ref.offset) + (1 if k % 2 == 0 else -1) * np.asarray(ref.amplitude, dtype=float)
        inside = (t_eval >= t0) & (t_eval < t1)
        # Evaluate at the samples of this segment and at t1, whose state starts the next segment.
        times = np.append(t_eval[inside], t1)
        sol = solve_ivp(rhs, (t0, t1), y, method=method, rtol=rtol, atol=atol, args=(r,), t_eval=times)
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed on [{t0}, {t1}]: {sol.message}")
        nfev += sol.nfev
        q_out[inside] = sol.y[layout["q"], :-1].T
        y = sol.y[:, -1]
        q_out[t_eval == t1] = y[layout["q"]]
        t0, k = t1, k + 1
    return q_out, {"nfev": nfev}
