"""The actuation part, between the controller slot and the plant: an actuator limit, then the disturbance.

Contract: in, the controller's torque (n) [N m]; out, the torque the plant receives, connected to
its actuation input: clip(tau, -limit, limit) + d (+ the plant's joint friction tau_f(q'), when the scenario
gives one: a torque the plant has and no controller models). The limit is the actuator's, separate from any
bound a controller keeps itself (the fuzzy controller's S).
"""

import dataclasses

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder, InputPort, OutputPort
from pydrake.systems.primitives import Adder, ConstantVectorSource, Saturation, Sine

from afofc_drake.models.plant_config import PlantConfig, plant_effort_limits
from afofc_drake.systems.joint_friction import FrictionConfig, JointFriction


@dataclasses.dataclass
class ActuationConfig:
    """An actuator limit between the controller and the plant (the controller's own bound S is separate)."""

    limit: str = "none"  # "none", "urdf" (the model file's effort limits), "declared" (those it declares) or "listed"
    values: list[float] = dataclasses.field(default_factory=list)  # [N m] per joint, for "listed"


@dataclasses.dataclass
class DisturbanceConfig:
    """A torque disturbance d the plant receives and no controller is told of."""

    kind: str = "none"  # "none", "constant" or "sinusoid": d in M q'' + C q' + G = tau + d
    amplitude: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])  # [N m] per joint
    frequency: float = 1.0  # [rad/s] sinusoid only
    phase: float = 0.0  # [rad] sinusoid only


def actuator_limits(actuation: ActuationConfig, plant_config: PlantConfig) -> np.ndarray | None:
    """Per-joint actuator limit [N m], or None for no limit."""
    if actuation.limit == "none":
        return None
    if actuation.limit == "listed":
        return np.asarray(actuation.values, dtype=float)
    limits = plant_effort_limits(plant_config)  # "urdf" (all declared: checked) or "declared" (inf where not)
    return limits if np.any(np.isfinite(limits)) else None


def add_actuation(builder: DiagramBuilder, actuation: ActuationConfig, disturbance: DisturbanceConfig,
                  plant_config: PlantConfig, tau: OutputPort, plant: MultibodyPlant, torque_input: InputPort,
                  friction: FrictionConfig | None = None) -> OutputPort:
    """Blocks [``actuator_limit``] [, ``disturbance``, ``disturbed_torque``], connected to ``torque_input`` (the
    plant's torque in velocity order, ``diagrams.plant.AddedPlant``); returns the applied-torque port."""
    add = builder.AddNamedSystem
    n = plant.num_velocities()
    limits = actuator_limits(actuation, plant_config)
    if limits is not None:
        limit = add("actuator_limit", Saturation(-limits, limits))
        builder.Connect(tau, limit.get_input_port())
        tau = limit.get_output_port()
    d = disturbance
    if d.kind != "none":
        amplitude = np.asarray(d.amplitude, dtype=float)
        if d.kind == "constant":
            source = add("disturbance", ConstantVectorSource(amplitude))
        else:
            source = add("disturbance", Sine(amplitude, np.full(n, d.frequency), np.full(n, d.phase)))
        disturbed = add("disturbed_torque", Adder(2, n))
        builder.Connect(tau, disturbed.get_input_port(0))
        builder.Connect(source.get_output_port(0), disturbed.get_input_port(1))
        tau = disturbed.get_output_port()
    if friction is not None and friction.active:  # the plant's own friction, which no controller models
        joint_friction = add("joint_friction", JointFriction(friction, n))
        builder.Connect(plant.get_state_output_port(), joint_friction.get_input_port())
        with_friction = add("torque_with_friction", Adder(2, n))
        builder.Connect(tau, with_friction.get_input_port(0))
        builder.Connect(joint_friction.get_output_port(), with_friction.get_input_port(1))
        builder.Connect(with_friction.get_output_port(), torque_input)
        return tau  # the logged applied torque is the actuator's; friction is the plant's
    builder.Connect(tau, torque_input)
    return tau
