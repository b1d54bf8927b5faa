"""Occupant ``computed-torque``: tau = M_m(q) (q_d'' + KD e2 + KP e1) + C_m(q, q') q' + G_m(q)   (eq. 4).

Drake's InverseDynamicsController on a model plant whose masses are computed_torque.model_mass_scale
x the plant's (1 = exact: e'' + KD e' + KP e = 0). It reads (q, q') or (q, v_hat) through
``add_state_estimate`` and keeps no torque bound itself.
"""

import numpy as np
from pydrake.systems.controllers import InverseDynamicsController
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.controllers.slot import ControllerInputs, ControllerOutputs, add_state_estimate
from afofc_drake.models.plant_config import make_loop_plant, scaled_mass_context
from afofc_drake.scenario import Scenario
from afofc_drake.validation import require_positive


def check_computed_torque(scenario: Scenario) -> None:
    require_positive("computed_torque.model_mass_scale", scenario.computed_torque.model_mass_scale)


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

