"""Occupant ``pd``: tau = KP e1 + KD e2, with gains.KP, KD read as torque gains [N m/rad, N m s/rad].

Drake's PidController with ki = 0; e2 from the plant (state feedback) or q_d' - v_hat from the
high-gain observer (output feedback). It keeps no torque bound itself.
"""

import numpy as np
from pydrake.systems.controllers import PidController
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.controllers.slot import ControllerInputs, ControllerOutputs, add_state_estimate
from afofc_drake.scenario import Scenario


def add_pd(builder: DiagramBuilder, scenario: Scenario, inputs: ControllerInputs) -> ControllerOutputs:
    """Block ``pd`` (PidController, ki = 0)."""
    n = inputs.num_joints
    pd = builder.AddNamedSystem("pd", PidController(kp=np.asarray(scenario.gains.KP, dtype=float), ki=np.zeros(n),
                                                    kd=np.asarray(scenario.gains.KD, dtype=float)))
    builder.Connect(add_state_estimate(builder, scenario, inputs), pd.get_input_port_estimated_state())
    builder.Connect(inputs.x_desired, pd.get_input_port_desired_state())
    return ControllerOutputs(pd.get_output_port_control(), np.full(n, np.inf))


