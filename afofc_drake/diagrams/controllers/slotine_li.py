"""Occupant ``slotine-li``: systems.SlotineLiController, tau = Y p_hat + K s, p_hat' = Gamma Y^T s.

It reads (q, q') or (q, v_hat) through ``add_state_estimate`` and keeps no torque bound itself.
"""

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.controllers.slot import ControllerInputs, ControllerOutputs, add_state_estimate
from afofc_drake.models.plant_config import two_link_arm_of
from afofc_drake.scenario import Scenario
from afofc_drake.systems.slotine_li_controller import SlotineLiController
from afofc_drake.validation import InputError, require_positive


def check_slotine_li(scenario: Scenario) -> None:
    if two_link_arm_of(scenario.plant) is None:
        raise InputError(f"controller: slotine-li needs a two-link arm (its regressor is the TwoLinkArm's), "
                         f"got plant {scenario.plant}")
    n = scenario.num_joints
    for name in ("Lambda", "K", "gamma"):
        value = getattr(scenario.slotine_li, name)
        if len(value) != n:
            raise InputError(f"slotine_li.{name} must have {n} entries (one per joint), got {len(value)}")
        require_positive(f"slotine_li.{name}", value)
    require_positive("slotine_li.model_mass_scale", scenario.slotine_li.model_mass_scale)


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
