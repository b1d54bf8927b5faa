"""The fuzzy controller as the controller slot's first occupant (state or output feedback).

    e  = (q_d - q, q_d' - q') or e_hat            (controller_slot.add_error_source)
    s  = phi_g0 B^T P e                           (sliding_gain, MatrixGain)
    x  = (q, q_d' - e2)                           (fuzzy_input, MatrixGain): (q, q') or (q, v_hat)
    tau = K clip(tau_d(x) + tau_s(s), -S_j, S_j)  (fuzzy_controller, robust_term, torque_sum, saturation,
                                                   joint_scale when K = diag(k) != I)
    S_j = min(S, effort_limit_j / k_j)            (the budget k_j S capped by the joint's effort limit)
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


def joint_scale(scenario: Scenario, inputs: ControllerInputs, budget: float) -> np.ndarray:
    """k (n) [-]: ones, listed, M_jj(q_home) / max_i M_ii(q_home), or per unit of inertia with the load covered
    (``laws.joint_scale.per_unit_inertia_scale``), from the plant (model knowledge)."""
    config = scenario.joint_scale
    if config.source == "listed":
        return np.asarray(config.values, dtype=float)
    inertia = np.diag(mass_matrix_at(inputs.plant, scenario.home))
    if config.source == "home_inertia":
        return inertia / inertia.max()
    if config.source == "per_unit_inertia":
        a = np.asarray(scenario.reference.amplitude, dtype=float)
        corners = (scenario.home - a, scenario.home, scenario.home + a)  # the reference's range, every joint at once
        gravity = np.max([np.abs(gravity_at(inputs.plant, q)) for q in corners], axis=0)
        wn = scenario.reference.wn
        load = joint_load(inertia, gravity, joint_damping(inputs.plant), square_wave_peak_velocity(a, wn),
                          square_wave_peak_acceleration(a, wn))
        return per_unit_inertia_scale(inertia, load, budget, config.reference_inertia, config.load_margin)
    return np.ones(inputs.num_joints)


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
    controller = add("fuzzy_controller", AdaptiveFuzzyController(basis, scenario.fuzzy, n, sample_period=h))
    robust = add("robust_term", RobustAdaptiveTerm(scenario.robust, n, sample_period=h))
    builder.Connect(fuzzy_input, controller.GetInputPort("x"))
    builder.Connect(sliding.get_output_port(), controller.GetInputPort("s"))
    builder.Connect(sliding.get_output_port(), robust.GetInputPort("s"))

    torque_sum = add("torque_sum", Adder(2, n))
    builder.Connect(controller.GetOutputPort("tau_d"), torque_sum.get_input_port(0))
    builder.Connect(robust.GetOutputPort("tau_s"), torque_sum.get_input_port(1))
    bound = scenario.fuzzy.torque_bound() + scenario.robust.torque_bound()  # S = S1 + S2, eq. (17)
    k = joint_scale(scenario, inputs, bound)
    # Each joint's budget k_j S is capped by its effort limit: S_j = min(S, limit_j / k_j) before the scale.
    per_joint = np.minimum(bound, plant_effort_limits(scenario.plant) / k)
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
