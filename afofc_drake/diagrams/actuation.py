"""The actuation part, between the controller slot and the plant: an actuator limit, then the disturbance.

Contract: in, the controller's torque (n) [N m]; out, the torque the plant receives, connected to
its actuation input: clip(tau, -limit, limit) + d. The limit is the actuator's, separate from any
bound a controller keeps itself (the fuzzy controller's S).
"""

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder, OutputPort
from pydrake.systems.primitives import Adder, ConstantVectorSource, Saturation, Sine

from afofc_drake.models.plant_config import plant_effort_limits
from afofc_drake.scenario import Scenario


def actuator_limits(scenario: Scenario) -> np.ndarray | None:
    """Per-joint actuator limit [N m], or None for no limit."""
    a = scenario.actuation
    if a.limit == "none":
        return None
    return np.asarray(a.values, dtype=float) if a.limit == "listed" else plant_effort_limits(scenario.plant)


def add_actuation(builder: DiagramBuilder, scenario: Scenario, tau: OutputPort, plant: MultibodyPlant) -> OutputPort:
    """Blocks [``actuator_limit``] [, ``disturbance``, ``disturbed_torque``]; returns the applied-torque port."""
    add = builder.AddNamedSystem
    n = plant.num_velocities()
    limits = actuator_limits(scenario)
    if limits is not None:
        limit = add("actuator_limit", Saturation(-limits, limits))
        builder.Connect(tau, limit.get_input_port())
        tau = limit.get_output_port()
    d = scenario.disturbance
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
    builder.Connect(tau, plant.get_actuation_input_port())
    return tau
