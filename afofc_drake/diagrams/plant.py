"""The plant slot: the scenario's arm as a MultibodyPlant (continuous, or discrete on the controller's clock), at
rest at the home posture, with its own joint friction where the scenario gives one.

Contract: ``AddedPlant.plant.get_state_output_port()`` gives (q [rad], q' [rad/s]) (2n), and
``AddedPlant.torque_input`` takes the applied torque (n) [N m] in velocity order. A file whose actuators are
declared in another order than its joints' (a URDF's transmissions, or its joints out of tree order) gets a
``MatrixGain`` ``actuator_order`` in front of the plant's actuation port: each actuator is fed its own joint's
torque. The joint friction tau_f(q') (``joint_friction``, ``torque_with_friction``) is the plant's: a torque
it has and no controller models, added to the applied torque behind ``torque_input``.
"""

import dataclasses

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder, InputPort
from pydrake.systems.primitives import Adder, MatrixGain

from afofc_drake.models.plant_config import PlantConfig, make_loop_plant
from afofc_drake.systems.joint_friction import FrictionConfig, JointFriction
from afofc_drake.validation import InputError


@dataclasses.dataclass
class AddedPlant:
    plant: MultibodyPlant
    torque_input: InputPort  # (n) [N m] the applied torque, in velocity order


def actuator_order(plant: MultibodyPlant, where: str = "plant") -> np.ndarray | None:
    """B^T, the map from velocity order to actuator order (u = B^T tau, B = ``MakeActuationMatrix()``), or None
    when the actuators are in velocity order already. InputError unless there is exactly one actuator per joint."""
    B = plant.MakeActuationMatrix()
    n = plant.num_velocities()
    if B.shape != (n, n) or not (np.all(np.isin(B, (0.0, 1.0))) and np.all(B.sum(0) == 1) and np.all(B.sum(1) == 1)):
        raise InputError(f"{where}: the arm needs exactly one actuator on each of its {n} joints; it has "
                         f"{B.shape[1]} actuators on {int(np.count_nonzero(B.sum(1)))} joints")
    return None if np.array_equal(B, np.eye(n)) else B.T


def add_plant(*, config: PlantConfig, builder: DiagramBuilder, home, friction: FrictionConfig | None = None,
              time_step: float = 0.0, approximation: str = "lagged") -> AddedPlant:
    """Add the block ``plant`` [, ``actuator_order``] [, ``joint_friction``, ``torque_with_friction``]; its default
    state is (``home`` [rad], 0), where the reference starts too. ``time_step`` > 0 [s]: a discrete plant
    (``approximation``: ``lagged`` or ``sap``, both implicit in joint damping), whose joint limits act."""
    plant = builder.AddNamedSystem("plant", make_loop_plant(config, time_step, approximation))
    plant.SetDefaultPositions(home)
    n = plant.num_velocities()
    order = actuator_order(plant, f"plant ({config})")
    torque_input = plant.get_actuation_input_port()
    if order is not None:
        mapping = builder.AddNamedSystem("actuator_order", MatrixGain(order))
        builder.Connect(mapping.get_output_port(), torque_input)
        torque_input = mapping.get_input_port()
    if friction is not None and friction.active:
        joint_friction = builder.AddNamedSystem("joint_friction", JointFriction(friction, n))
        builder.Connect(plant.get_state_output_port(), joint_friction.get_input_port())
        with_friction = builder.AddNamedSystem("torque_with_friction", Adder(2, n))
        builder.Connect(joint_friction.get_output_port(), with_friction.get_input_port(1))
        builder.Connect(with_friction.get_output_port(), torque_input)
        torque_input = with_friction.get_input_port(0)
    return AddedPlant(plant=plant, torque_input=torque_input)
