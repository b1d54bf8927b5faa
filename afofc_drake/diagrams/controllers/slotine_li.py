"""``controller: !SlotineLi {Lambda, K, gamma, model_mass_scale}``: systems.SlotineLiController on Pinocchio's
inertial-parameter regressor, any arm.

    tau = Y(q, q', v_r, a_r) p_hat + K s,   p_hat' = Gamma Y^T s,   p: 10 inertial parameters a link

The initial estimate is the plant's own parameters x ``model_mass_scale`` (a model with every link's mass,
first and second moments off by that factor). It reads (q, q') or (q, v_hat) through ``add_state_estimate``
and keeps no torque bound itself.
"""

import dataclasses

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.controllers.slot import ControllerInputs, ControllerOutputs, add_state_estimate
from afofc_drake.models.plant_config import load_plant_robot
from afofc_drake.models.regressors import InertialRegressor
from afofc_drake.systems.slotine_li_controller import SlotineLiController
from afofc_drake.validation import CheckContext, require_per_joint, require_positive


@dataclasses.dataclass
class SlotineLi:
    """Slotine-Li adaptive control: s = e2 + Lambda e1, p the 10 inertial parameters of every link."""

    Lambda: list[float] = dataclasses.field(default_factory=lambda: [10.0, 10.0])  # [1/s] per joint
    K: list[float] = dataclasses.field(default_factory=lambda: [400.0, 400.0])  # [N m s/rad] per joint
    gamma: list[float] = dataclasses.field(default_factory=lambda: [50.0, 50.0])  # adaptation gain of each link's 10
    model_mass_scale: float = 1.0  # [-] initial estimates p_hat(0) = the plant's parameters x this

    PER_JOINT = ("Lambda", "K", "gamma")

    def validate(self, context: CheckContext) -> None:
        prefix, num_joints = context.prefix, context.num_joints
        for name in self.PER_JOINT:
            require_per_joint(f"{prefix}.{name}", getattr(self, name), num_joints)
            require_positive(f"{prefix}.{name}", getattr(self, name))
        require_positive(f"{prefix}.model_mass_scale", self.model_mass_scale)


def add_slotine_li(*, config: SlotineLi, builder: DiagramBuilder, inputs: ControllerInputs) -> ControllerOutputs:
    """Block ``slotine_li`` (SlotineLiController), its parameters starting at model_mass_scale x the plant's."""
    robot = load_plant_robot(inputs.plant_config)
    regressor = InertialRegressor(robot.pin_model, robot.pin_to_drake_v)
    # Pinocchio orders the parameters by its joints: link k's ten take the gain of its Drake joint.
    gamma = np.repeat(np.asarray(config.gamma, dtype=float)[robot.pin_to_drake_v], 10)
    controller = builder.AddNamedSystem("slotine_li", SlotineLiController(
        regressor, config.Lambda, config.K, gamma, regressor.parameters() * config.model_mass_scale))
    builder.Connect(add_state_estimate(builder=builder, inputs=inputs), controller.GetInputPort("x"))
    builder.Connect(inputs.x_desired, controller.GetInputPort("x_desired"))
    builder.Connect(inputs.a_desired, controller.GetInputPort("a_desired"))
    return ControllerOutputs(controller.GetOutputPort("tau"), np.full(inputs.num_joints, np.inf))
