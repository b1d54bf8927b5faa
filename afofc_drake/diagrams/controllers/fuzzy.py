"""The fuzzy controller as the controller slot's first occupant (state or output feedback).

    e  = (q_d - q, q_d' - q') or e_hat            (slot.add_error_source)
    s  = phi_g0 B^T P e                           (sliding_gain, MatrixGain)
    x  = (q, q_d' - e2)                           (fuzzy_input, MatrixGain): (q, q') or (q, v_hat)
    tau = K clip(B tau_d(x) + tau_s(s), -S_j, S_j)   (fuzzy_controller, [fuzzy_budget], robust_term, torque_sum,
                                                     saturation, joint_scale when K = diag(k) != I)
    S_j = min(b_j S1 + S2, effort_limit_j / k_j)      (the budget capped by the joint's effort limit)
    B = diag(b), b_j >= 1 with joint j's Gd / b_j: a wider fuzzy box where the joint's load needs it
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, MatrixGain, Saturation

from afofc_drake.diagrams.controllers.slot import (
    ControllerInputs,
    ControllerOutputs,
    add_error_source,
    add_velocity_from_error,
)
from afofc_drake.laws.fuzzy import make_rule_base
from afofc_drake.laws.joint_scale import (
    budget_factor,
    joint_load,
    per_unit_inertia_scale,
    square_wave_peak_acceleration,
    square_wave_peak_velocity,
)
from afofc_drake.models.plant_config import plant_effort_limits
from afofc_drake.models.robots import gravity_at, joint_damping, mass_matrix_at
from afofc_drake.scenario import Scenario
from afofc_drake.systems import AdaptiveFuzzyController, RobustAdaptiveTerm
from afofc_drake.systems.parameter_monitor import ParameterMonitor
from afofc_drake.systems.sliding_gain import sliding_gain_matrix


def joint_scale(scenario: Scenario, inputs: ControllerInputs) -> np.ndarray:
    """k (n) [-]: ones, listed, M_jj(q_home) / max_i M_ii(q_home) or M_jj(q_home) / M_ref, from the plant
    (model knowledge)."""
    config = scenario.joint_scale
    if config.source == "listed":
        return np.asarray(config.values, dtype=float)
    if config.source == "none":
        return np.ones(inputs.num_joints)
    inertia = np.diag(mass_matrix_at(inputs.plant, scenario.home))
    if config.source == "home_inertia":
        return inertia / inertia.max()
    return per_unit_inertia_scale(inertia, config.reference_inertia)


def joint_budget_factor(scenario: Scenario, inputs: ControllerInputs, k: np.ndarray) -> np.ndarray:
    """b (n) >= 1 under ``per_unit_inertia`` (``laws.joint_scale.budget_factor``, the load from the URDF along
    the reference); ones otherwise."""
    config = scenario.joint_scale
    if config.source != "per_unit_inertia" or config.load_margin == 0:
        return np.ones(inputs.num_joints)
    a = np.asarray(scenario.reference.amplitude, dtype=float)
    corners = (scenario.home - a, scenario.home, scenario.home + a)  # the reference's range, every joint at once
    gravity = np.max([np.abs(gravity_at(inputs.plant, q)) for q in corners], axis=0)
    wn = scenario.reference.wn
    inertia = np.diag(mass_matrix_at(inputs.plant, scenario.home))
    load = joint_load(inertia, gravity, joint_damping(inputs.plant), square_wave_peak_velocity(a, wn),
                      square_wave_peak_acceleration(a, wn))
    return budget_factor(load, k, scenario.fuzzy.torque_bound(), scenario.robust.torque_bound(), config.load_margin)


def add_fuzzy_controller(builder: DiagramBuilder, scenario: Scenario, inputs: ControllerInputs) -> ControllerOutputs:
    """The adaptive fuzzy controller with the robust term and the bound S = S1 + S2 (eq. 17)."""
    n = inputs.num_joints
    add = builder.AddNamedSystem
    e_port = add_error_source(builder, scenario, inputs)

    g = scenario.gains
    sliding = add("sliding_gain", MatrixGain(sliding_gain_matrix(np.diag(g.KP), np.diag(g.KD), np.diag(g.Q), g.phi_g0)))
    builder.Connect(e_port, sliding.get_input_port())

    # x = (q, q_d' - e2): (q, q') under state feedback, (q, v_hat) under output feedback.
    fuzzy_input = add_velocity_from_error(builder, scenario, inputs, e_port, "fuzzy_input", "fuzzy_input_signals")

    # Position sets centred on the home posture (the paper's arm: home = 0).
    basis = make_rule_base(scenario.fuzzy.rule_base, n, scenario.home)
    h = scenario.sampling.period  # 0: continuous; > 0: discrete Theta and theta_s, one step a tick
    k = joint_scale(scenario, inputs)
    b = joint_budget_factor(scenario, inputs, k)  # ones but where a joint's load needs a wider fuzzy box
    controller = add("fuzzy_controller", AdaptiveFuzzyController(
        basis, scenario.fuzzy, n, sample_period=h, gain_scale=None if np.all(b == 1.0) else 1.0 / b))
    robust = add("robust_term", RobustAdaptiveTerm(scenario.robust, n, sample_period=h))
    builder.Connect(fuzzy_input, controller.GetInputPort("x"))
    builder.Connect(sliding.get_output_port(), controller.GetInputPort("s"))
    builder.Connect(sliding.get_output_port(), robust.GetInputPort("s"))

    torque_sum = add("torque_sum", Adder(2, n))
    tau_d = controller.GetOutputPort("tau_d")
    if not np.all(b == 1.0):
        budget = add("fuzzy_budget", MatrixGain(np.diag(b)))
        builder.Connect(tau_d, budget.get_input_port())
        tau_d = budget.get_output_port()
    builder.Connect(tau_d, torque_sum.get_input_port(0))
    builder.Connect(robust.GetOutputPort("tau_s"), torque_sum.get_input_port(1))
    # S_j = b_j S1 + S2 (eq. 17, with joint j's fuzzy box b_j times wider), and each joint's budget k_j S_j
    # capped by its effort limit: S_j = min(b_j S1 + S2, limit_j / k_j) before the scale.
    bounds = b * scenario.fuzzy.torque_bound() + scenario.robust.torque_bound()
    per_joint = np.minimum(bounds, plant_effort_limits(scenario.plant) / k)
    saturation = add("saturation", Saturation(-per_joint, per_joint))
    builder.Connect(torque_sum.get_output_port(), saturation.get_input_port())
    tau = saturation.get_output_port()
    if not np.all(k == 1.0):
        scale = add("joint_scale", MatrixGain(np.diag(k)))
        builder.Connect(tau, scale.get_input_port())
        tau = scale.get_output_port()

    monitor = add("theta_monitor", ParameterMonitor(basis.num_rules * n))
    builder.Connect(controller.GetOutputPort("theta"), monitor.get_input_port())
    signals = {
        "e_used": e_port,
        "fuzzy_input": fuzzy_input,
        "tau_d": controller.GetOutputPort("tau_d"),
        "tau_s": robust.GetOutputPort("tau_s"),
        "theta_s": robust.GetOutputPort("theta_s"),
        "theta_summary": monitor.get_output_port(),
    }
    return ControllerOutputs(tau, per_joint * k, signals)
