"""Occupant ``slotine-li``: systems.SlotineLiController on Pinocchio's inertial-parameter regressor, any arm.

    tau = Y(q, q', v_r, a_r) p_hat + K s,   p_hat' = Gamma Y^T s,   p: 10 inertial parameters a link

The initial estimate is the plant's own parameters x ``slotine_li.model_mass_scale`` (a model with every
link's mass, first and second moments off by that factor). It reads (q, q') or (q, v_hat) through
``add_state_estimate`` and keeps no torque bound itself.
"""

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.controllers.slot import ControllerInputs, ControllerOutputs, add_state_estimate
from afofc_drake.models.plant_config import load_plant_robot
from afofc_drake.models.regressors import InertialRegressor
from afofc_drake.scenario import Scenario
from afofc_drake.systems.slotine_li_controller import SlotineLiController
from afofc_drake.validation import InputError, require_positive


def check_slotine_li(scenario: Scenario) -> None:
    n = scenario.num_joints
    for name in ("Lambda", "K", "gamma"):
        value = getattr(scenario.slotine_li, name)
        if len(value) != n:
            raise InputError(f"slotine_li.{name} must have {n} entries (one per joint), got {len(value)}")
        require_positive(f"slotine_li.{name}", value)
    require_positive("slotine_li.model_mass_scale", scenario.slotine_li.model_mass_scale)


def add_slotine_li(builder: DiagramBuilder, scenario: Scenario, inputs: ControllerInputs) -> ControllerOutputs:
    """Block ``slotine_li`` (SlotineLiController), its parameters starting at model_mass_scale x the plant's."""
    robot = load_plant_robot(scenario.plant)
    regressor = InertialRegressor(robot.pin_model, robot.pin_to_drake_v)
    config = scenario.slotine_li
    # Pinocchio orders the parameters by its joints: link k's ten take the gain of its Drake joint.
    gamma = np.repeat(np.asarray(config.gamma, dtype=float)[robot.pin_to_drake_v], 10)
    controller = builder.AddNamedSystem("slotine_li", SlotineLiController(
        regressor, config.Lambda, config.K, gamma, regressor.parameters() * config.model_mass_scale))
    builder.Connect(add_state_estimate(builder, scenario, inputs), controller.GetInputPort("x"))
    builder.Connect(inputs.x_desired, controller.GetInputPort("x_desired"))
    builder.Connect(inputs.a_desired, controller.GetInputPort("a_desired"))
    return ControllerOutputs(controller.GetOutputPort("tau"), np.full(inputs.num_joints, np.inf))
