"""The fuzzy controller as the controller slot's first occupant (state or output feedback).

    e  = (q_d - q, q_d' - q') or e_hat            (controller_slot.add_error_source)
    s  = phi_g0 B^T P e                           (sliding_gain, MatrixGain)
    x  = (q, q_d' - e2)                           (fuzzy_input, MatrixGain): (q, q') or (q, v_hat)
    tau = K clip(tau_d(x) + tau_s(s), -S, S)      (fuzzy_controller, robust_term, torque_sum, saturation,
                                                   joint_scale when K = diag(k) != I)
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
from afofc_drake.models.robots import mass_matrix_at
from afofc_drake.scenario import Scenario
from afofc_drake.systems import AdaptiveFuzzyController, RobustAdaptiveTerm
from afofc_drake.systems.parameter_monitor import ParameterMonitor
from afofc_drake.systems.sliding_gain import sliding_gain_matrix


def joint_scale(scenario: Scenario, inputs: ControllerInputs) -> np.ndarray:
    """k (n) [-]: ones, listed, or M_jj(q_home) / max_i M_ii(q_home) from the plant (model knowledge)."""
    source = scenario.joint_scale.source
    if source == "listed":
        return np.asarray(scenario.joint_scale.values, dtype=float)
    if source == "home_inertia":
        inertia = np.diag(mass_matrix_at(inputs.plant, scenario.home))
        return inertia / inertia.max()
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
    saturation = add("saturation", Saturation(np.full(n, -bound), np.full(n, bound)))
    builder.Connect(torque_sum.get_output_port(), saturation.get_input_port())
    tau = saturation.get_output_port()
    k = joint_scale(scenario, inputs)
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
    return ControllerOutputs(tau, bound * k, signals)
