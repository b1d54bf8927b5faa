"""``controller: !Pd {kp, kd}``: tau = kp e1 + kd e2, torque gains [N m/rad, N m s/rad].

Drake's PidController with ki = 0; e2 from the plant (state feedback) or q_d' - v_hat from the
high-gain observer (output feedback). It keeps no torque bound itself.
"""

import dataclasses

import numpy as np
from pydrake.systems.controllers import PidController
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.controllers.slot import ControllerInputs, ControllerOutputs, add_state_estimate
from afofc_drake.validation import CheckContext, require_positive_gains


@dataclasses.dataclass
class Pd:
    """PD in torque units (not per unit of inertia, unlike the fuzzy controller's gains)."""

    kp: list[float] = dataclasses.field(default_factory=lambda: [150.0, 150.0])  # [N m/rad] per joint
    kd: list[float] = dataclasses.field(default_factory=lambda: [120.0, 120.0])  # [N m s/rad] per joint

    PER_JOINT = ("kp", "kd")

    def validate(self, context: CheckContext) -> None:
        require_positive_gains(context, self)


def add_pd(*, config: Pd, builder: DiagramBuilder, inputs: ControllerInputs) -> ControllerOutputs:
    """Block ``pd`` (PidController, ki = 0)."""
    n = inputs.num_joints
    pd = builder.AddNamedSystem("pd", PidController(kp=np.asarray(config.kp, dtype=float), ki=np.zeros(n),
                                                    kd=np.asarray(config.kd, dtype=float)))
    builder.Connect(add_state_estimate(builder=builder, inputs=inputs), pd.get_input_port_estimated_state())
    builder.Connect(inputs.x_desired, pd.get_input_port_desired_state())
    return ControllerOutputs(pd.get_output_port_control(), np.full(n, np.inf))
