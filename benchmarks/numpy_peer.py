"""The output-feedback loop of an arm preset hand-written in numpy with Pinocchio's ABA: the peer the Drake loop is
timed against in bench_peers.py.

The same law as the diagram (observer eq. 13, s = phi_g0 B^T P e, the per-joint fuzzy basis and its projected
law with each joint's budget factor b_j: its output b_j Theta_j, its rate Gd b_j^(r - 1), eq. 17's bound b_j S1 + S2;
the robust term, the per-joint saturation and scale, the URDF's effort limit, the reference filter) and the
same integration: Drake's RungeKutta3Integrator stages (k1 at t, k2 at t + h/2 from x + h/2 k1, k3 at t + h from
x - h k1 + 2 h k2; x + h/6 (k1 + 4 k2 + k3)) at the preset's fixed step. Vectorised numpy throughout, as a user
would write it; the constants come from the scenario through the package's own helpers (they are set-up, not
the loop). The square wave's level is that of the step's start (the steps land on every jump).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pinocchio as pin

from afofc_drake.diagrams.controllers.fuzzy import joint_budget_factor, joint_scale
from afofc_drake.laws.fuzzy import PerJointBasis
from afofc_drake.laws.joint_scale import adaptation_gains
from afofc_drake.models.plant_config import load_plant_robot, plant_effort_limits
from afofc_drake.scenario import Scenario
from afofc_drake.systems.sliding_gain import sliding_gain_matrix


def peer_loop(scenario: Scenario):
    """(run(), layout): ``run()`` integrates the scenario and returns q at every step (steps + 1, n)."""
    s = scenario
    assert s.feedback == "output" and s.controller.fuzzy.rule_base == "per_joint" and not s.simulator.use_error_control
    robot = load_plant_robot(s.plant)
    model, data = robot.pin_model, robot.pin_model.createData()
    perm, inv = robot.pin_to_drake_v, np.argsort(robot.pin_to_drake_v)
    n = robot.num_joints
    g, fz, rb, ob, ref = s.controller.gains, s.controller.fuzzy, s.controller.robust, s.observer, s.reference
    K = sliding_gain_matrix(np.diag(g.KP), np.diag(g.KD), np.diag(g.Q), g.phi_g0)
    H1, H2 = ob.matrices(n)
    A_obs = np.block([[-H1 / ob.eps, np.eye(n)], [-H2 / ob.eps**2, np.zeros((n, n))]])
    B_obs = np.vstack([H1 / ob.eps, H2 / ob.eps**2])
    basis = PerJointBasis(n, s.home)
    R = basis.num_rules
    effort = plant_effort_limits(s.plant)
    inputs = SimpleNamespace(plant=robot.plant, home=s.home, num_joints=n, reference=s.reference, plant_config=s.plant,
                             effort_limits=effort)
    k = joint_scale(s.controller.joint_scale, inputs)
    # b_j: joint j's fuzzy output B Theta_j where its load needs a wider box, its rate Gd b_j^(r - 1) (eq. 17's S1
    # widened to b_j S1)
    b = joint_budget_factor(s.controller, inputs, k)
    gamma = adaptation_gains(fz.gamma, b, fz.rate_follows_budget)
    S = np.minimum(b * fz.torque_bound() + rb.torque_bound(), effort / k)
    damping = model.damping[inv]  # Drake's plant has the URDF's joint damping; Pinocchio's ABA does not
    wn, half = ref.wn, ref.period / 2
    offset, amplitude = np.asarray(ref.offset, dtype=float), np.asarray(ref.amplitude, dtype=float)
    sizes = {"q": n, "v": n, "qd": n, "vd": n, "e_hat": 2 * n, "theta": R * n, "theta_s": 1}
    layout, start = {}, 0
    for key, size in sizes.items():
        layout[key] = slice(start, start + size)
        start += size
    iq, iv, iqd, ivd, ie, ith, its = (layout[key] for key in sizes)

    def rhs(y, r):
        q, v, qd, vd, e = y[iq], y[iv], y[iqd], y[ivd], y[ie]
        theta, theta_s = y[ith], y[its][0]
        sl = K @ e
        Xi = basis(np.concatenate([q, vd - e[n:]]))
        tanh = np.tanh(sl / rb.eps0)
        tau_d = b * np.einsum("jr,jr->j", theta.reshape(n, R), Xi)
        tau = np.clip(k * np.clip(tau_d + theta_s * tanh, -S, S), -effort, effort)
        qdd = pin.aba(model, data, q[perm], v[perm], (tau - damping * v)[perm])[inv]
        raw = ((gamma * sl)[:, None] * Xi).reshape(-1)
        out = np.empty_like(y)
        out[iq], out[iv], out[iqd] = v, qdd, vd
        out[ivd] = wn**2 * (r - qd) - 2 * wn * vd
        out[ie] = A_obs @ e + B_obs @ (qd - q)
        above, below = (theta > fz.hi) & (raw > 0), (theta < fz.lo) & (raw < 0)
        out[ith] = np.where(above, 1 + (fz.hi - theta) / fz.delta, np.where(below, 1 + (theta - fz.lo) / fz.delta,
                                                                                 1.0)) * raw
        rate = rb.gamma * sl @ tanh
        if (theta_s > rb.hi and rate > 0) or (theta_s < rb.lo and rate < 0):
            rate *= 1 + ((rb.hi - theta_s) if rate > 0 else (theta_s - rb.lo)) / rb.delta
        out[its] = rate
        return out

    h = s.simulator.max_step_size
    steps = round(s.duration / h)

    def run() -> np.ndarray:
        y = np.zeros(start)
        y[iq] = y[iqd] = s.home
        y[ith], y[its] = fz.theta0, rb.theta_s0
        qs = np.empty((steps + 1, n))
        qs[0] = y[iq]
        for step in range(steps):
            t = step * h
            level = amplitude if int(np.floor(t / half + 1e-9)) % 2 == 0 else -amplitude
            r = offset + level
            k1 = rhs(y, r)
            k2 = rhs(y + h / 2 * k1, r)
            k3 = rhs(y - h * k1 + 2 * h * k2, r)
            y = y + h / 6 * (k1 + 4 * k2 + k3)
            qs[step + 1] = y[iq]
        return qs

    return run, layout
