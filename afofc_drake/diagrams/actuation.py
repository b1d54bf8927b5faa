"""The actuation part, between the controller slot and the plant: an actuator limit, then the disturbance.

Contract: in, the controller's torque (n) [N m]; out, the torque the plant receives, connected to the plant's
torque input (``diagrams.plant.AddedPlant.torque_input``): clip(tau, -limit, limit) + d. The limit is the
actuator's, separate from any bound a controller keeps itself (the fuzzy controller's S). The plant's own joint
friction is the plant's part (``diagrams.plant``), behind that input.
"""

import dataclasses

import numpy as np
from pydrake.systems.framework import DiagramBuilder, InputPort, OutputPort
from pydrake.systems.primitives import Adder, ConstantVectorSource, Saturation, Sine

from afofc_drake.models.plant_config import PlantConfig, plant_effort_limits
from afofc_drake.validation import (
    CheckContext,
    InputError,
    require_finite,
    require_listed_values,
    require_nonnegative,
    require_per_joint,
)

ACTUATOR_LIMIT_SOURCES = ("none", "urdf", "declared", "listed")
DISTURBANCE_KINDS = ("none", "constant", "sinusoid")


@dataclasses.dataclass
class ActuationConfig:
    """An actuator limit between the controller and the plant (the controller's own bound S is separate)."""

    limit: str = "none"  # "none", "urdf" (the model file's effort limits), "declared" (those it declares) or "listed"
    values: list[float] = dataclasses.field(default_factory=list)  # [N m] per joint, for "listed"

    def validate(self, context: CheckContext) -> None:
        """The source, its values, and (``urdf``, with ``context.plant``) a limit on every joint of the model."""
        if self.limit not in ACTUATOR_LIMIT_SOURCES:
            raise InputError(f"{context.field('limit')} must be one of {ACTUATOR_LIMIT_SOURCES}, got {self.limit!r}")
        require_listed_values(context, "limit", "values", self)
        if self.limit == "urdf" and context.plant is not None and \
                not np.all(np.isfinite(plant_effort_limits(context.plant))):
            raise InputError(f"{context.field('limit')}: urdf, but the model file of {context.plant} declares no "
                             "effort limit on some joints; use limit: listed with values")


@dataclasses.dataclass
class DisturbanceConfig:
    """A torque disturbance d the plant receives and no controller is told of."""

    kind: str = "none"  # "none", "constant" or "sinusoid": d in M q'' + C q' + G = tau + d
    amplitude: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])  # [N m] per joint
    frequency: float = 1.0  # [rad/s] sinusoid only
    phase: float = 0.0  # [rad] sinusoid only

    def validate(self, context: CheckContext) -> None:
        if self.kind not in DISTURBANCE_KINDS:
            raise InputError(f"{context.field('kind')} must be one of {DISTURBANCE_KINDS}, got {self.kind!r}")
        if self.kind != "none":  # with no disturbance its amplitude is not read
            require_per_joint(context.field("amplitude"), self.amplitude, context.num_joints)
        require_finite(context.field("amplitude"), self.amplitude)
        require_nonnegative(context.field("frequency"), self.frequency)
        require_finite(context.field("phase"), self.phase)


def actuator_limits(actuation: ActuationConfig, plant_config: PlantConfig) -> np.ndarray | None:
    """Per-joint actuator limit [N m], or None for no limit."""
    if actuation.limit == "none":
        return None
    if actuation.limit == "listed":
        return np.asarray(actuation.values, dtype=float)
    limits = plant_effort_limits(plant_config)  # "urdf" (all declared: checked) or "declared" (inf where not)
    return limits if np.any(np.isfinite(limits)) else None


def add_actuation(*, config: ActuationConfig, disturbance: DisturbanceConfig, builder: DiagramBuilder,
                  plant_config: PlantConfig, tau: OutputPort, plant_torque: InputPort) -> OutputPort:
    """Blocks [``actuator_limit``] [, ``disturbance``, ``disturbed_torque``] between the controller's ``tau`` and
    ``plant_torque`` (the plant's torque input in velocity order, ``diagrams.plant.AddedPlant.torque_input``);
    returns the applied-torque port (``tau`` itself when the part adds no block)."""
    add = builder.AddNamedSystem
    n = tau.size()
    limits = actuator_limits(config, plant_config)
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
    builder.Connect(tau, plant_torque)
    return tau
