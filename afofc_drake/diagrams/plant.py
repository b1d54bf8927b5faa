"""The plant slot: the scenario's arm as a continuous MultibodyPlant, at rest at the home posture.

Contract: the returned plant's ``get_state_output_port()`` gives (q [rad], q' [rad/s]) (2n) and its
``get_actuation_input_port()`` takes the applied torque (n) [N m], actuator order = velocity order.
"""

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.models.plant_config import PlantConfig, make_loop_plant
from afofc_drake.validation import InputError


def add_plant(builder: DiagramBuilder, config: PlantConfig, home) -> MultibodyPlant:
    """Add the block ``plant``; its default state is (``home`` [rad], 0), where the reference starts too."""
    plant = builder.AddNamedSystem("plant", make_loop_plant(config))
    n = plant.num_velocities()
    if not np.array_equal(plant.MakeActuationMatrix(), np.eye(n)):
        raise InputError(f"plant: the actuators of {config} are not one per joint in velocity order")
    plant.SetDefaultPositions(home)
    return plant
