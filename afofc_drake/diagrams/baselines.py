"""Baseline occupants of the controller slot, each built by its own function (see controller_slot).

    computed-torque   tau = M_m(q) (q_d'' + KD e2 + KP e1) + C_m(q, q') q' + G_m(q)      (eq. 4)
                      Drake's InverseDynamicsController on a model plant whose masses are
                      computed_torque.model_mass_scale x the plant's (1 = exact: e'' + KD e' + KP e = 0)
    pd                tau = KP e1 + KD e2 (gains.KP, KD as torque gains [N m/rad, N m s/rad]),
                      Drake's PidController with ki = 0; e2 from the plant (state feedback) or
                      q_d' - v_hat from the high-gain observer (output feedback)
    slotine-li        systems.SlotineLiController (two-link arms): tau = Y p_hat + K s, p_hat' = Gamma Y^T s

Each reads (q, q') or (q, v_hat) through ``add_state_estimate``; none bounds its torque itself (the
actuation part's limit applies to every controller alike).
"""

import numpy as np
from pydrake.systems.controllers import InverseDynamicsController, PidController
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.controller_slot import ControllerInputs, ControllerOutputs, add_state_estimate
from afofc_drake.models.plant_config import make_loop_plant, scaled_mass_context, two_link_arm_of
from afofc_drake.scenario import Scenario
from afofc_drake.systems.slotine_li_controller import SlotineLiController


def add_computed_torque(builder: DiagramBuilder, scenario: Scenario, inputs: ControllerInputs) -> ControllerOutputs:
    """Block ``computed_torque`` (InverseDynamicsController on its own model plant)."""
    n = inputs.num_joints
    model = make_loop_plant(scenario.plant)  # the controller's own copy: the plant's URDF, masses scaled
    context = scaled_mass_context(model, scenario.computed_torque.model_mass_scale)
    controller = builder.AddNamedSystem("computed_torque", InverseDynamicsController(
        model, kp=np.asarray(scenario.gains.KP, dtype=float), ki=np.zeros(n), kd=np.asarray(scenario.gains.KD, dtype=float),
        has_reference_acceleration=True, plant_context=context))
    builder.Connect(add_state_estimate(builder, scenario, inputs), controller.get_input_port_estimated_state())
    builder.Connect(inputs.x_desired, controller.get_input_port_desired_state())
    builder.Connect(inputs.a_desired, controller.get_input_port_desired_acceleration())
    return ControllerOutputs(controller.get_output_port_generalized_force(), np.full(n, np.inf))


def add_pd(builder: DiagramBuilder, scenario: Scenario, inputs: ControllerInputs) -> ControllerOutputs:
    """Block ``pd`` (PidController, ki = 0)."""
    n = inputs.num_joints
    pd = builder.AddNamedSystem("pd", PidController(kp=np.asarray(scenario.gains.KP, dtype=float), ki=np.zeros(n),
                                                    kd=np.asarray(scenario.gains.KD, dtype=float)))
    builder.Connect(add_state_estimate(builder, scenario, inputs), pd.get_input_port_estimated_state())
    builder.Connect(inputs.x_desired, pd.get_input_port_desired_state())
    return ControllerOutputs(pd.get_output_port_control(), np.full(n, np.inf))


def add_slotine_li(builder: DiagramBuilder, scenario: Scenario, inputs: ControllerInputs) -> ControllerOutputs:
    """Block ``slotine_li`` (SlotineLiController), its masses starting at model_mass_scale x the plant's."""
    arm = two_link_arm_of(scenario.plant)
    config = scenario.slotine_li
    controller = builder.AddNamedSystem("slotine_li", SlotineLiController(
        arm, config.Lambda, config.K, config.gamma, np.array([arm.m1, arm.m2]) * config.model_mass_scale))
    builder.Connect(add_state_estimate(builder, scenario, inputs), controller.GetInputPort("x"))
    builder.Connect(inputs.x_desired, controller.GetInputPort("x_desired"))
    builder.Connect(inputs.a_desired, controller.GetInputPort("a_desired"))
    return ControllerOutputs(controller.GetOutputPort("tau"), np.full(inputs.num_joints, np.inf))
