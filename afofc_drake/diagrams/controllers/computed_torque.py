"""``controller: !ComputedTorque {kp, kd, model_mass_scale}``:
tau = M_m(q) (q_d'' + kd e2 + kp e1) + C_m(q, q') q' + G_m(q)   (eq. 4).

Drake's InverseDynamicsController on a model plant whose masses are model_mass_scale x the plant's
(1 = exact: e'' + kd e' + kp e = 0). It reads (q, q') or (q, v_hat) through ``add_state_estimate`` and
keeps no torque bound itself.
"""

import dataclasses

import numpy as np
from pydrake.systems.controllers import InverseDynamicsController
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.controllers.slot import ControllerInputs, ControllerOutputs, add_state_estimate
from afofc_drake.models.plant_config import make_loop_plant, scaled_mass_context
from afofc_drake.validation import CheckContext, require_positive, require_positive_gains


@dataclasses.dataclass
class ComputedTorque:
    """Computed torque: gains of the error dynamics (per unit of inertia, as the fuzzy controller's KP, KD)."""

    kp: list[float] = dataclasses.field(default_factory=lambda: [150.0, 150.0])  # [1/s^2] per joint
    kd: list[float] = dataclasses.field(default_factory=lambda: [120.0, 120.0])  # [1/s] per joint
    model_mass_scale: float = 1.0  # [-] the controller's model: every link's mass (and inertia) x this; 1 = exact

    PER_JOINT = ("kp", "kd")

    def validate(self, context: CheckContext) -> None:
        require_positive_gains(context, self)
        require_positive(context.field("model_mass_scale"), self.model_mass_scale)


def add_computed_torque(*, config: ComputedTorque, builder: DiagramBuilder, inputs: ControllerInputs) -> ControllerOutputs:
    """Block ``computed_torque`` (InverseDynamicsController on its own model plant)."""
    n = inputs.num_joints
    model = make_loop_plant(inputs.plant_config)  # the controller's own copy: the plant's URDF, masses scaled
    context = scaled_mass_context(model, config.model_mass_scale)
    controller = builder.AddNamedSystem("computed_torque", InverseDynamicsController(
        model, kp=np.asarray(config.kp, dtype=float), ki=np.zeros(n), kd=np.asarray(config.kd, dtype=float),
        has_reference_acceleration=True, plant_context=context))
    builder.Connect(add_state_estimate(builder=builder, inputs=inputs), controller.get_input_port_estimated_state())
    builder.Connect(inputs.x_desired, controller.get_input_port_desired_state())
    builder.Connect(inputs.a_desired, controller.get_input_port_desired_acceleration())
    return ControllerOutputs(controller.get_output_port_generalized_force(), np.full(n, np.inf))
