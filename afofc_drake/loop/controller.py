"""The loop split at the process boundary, the controller's side: reference, error source (the observer under
output feedback) and the controller slot, reading the measured q (and, under state feedback, q') from an input
port that the controller process fixes from each status, and writing ``tau``.

The blocks are the in-process loop's own (``closed_loop.add_loop_reference``, ``add_controller_parts``), so that
fed the same q at the same ticks they compute the same torque to the last bit. The controller's model of the arm
(for its sizing) is a plant it builds for itself, outside the diagram.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, InputPort, OutputPort
from pydrake.systems.primitives import PassThrough, VectorLogSink

from afofc_drake.diagrams.torque_filter import add_torque_filter
from afofc_drake.loop.arm import require_discrete
from afofc_drake.loop.closed_loop import LoggedDiagram, Measured, add_controller_parts, add_loop_reference, log_signals
from afofc_drake.models.plant_config import make_loop_plant
from afofc_drake.scenario import Scenario, check_scenario


@dataclasses.dataclass
class ControllerLoop(LoggedDiagram):
    diagram: Diagram
    logger: VectorLogSink  # forced publish only
    logged_rows: dict[str, slice]
    scenario: Scenario
    num_joints: int
    q_input: InputPort  # (n) [rad] the status' measured q
    v_input: InputPort | None  # (n) [rad/s] the status' q' (state feedback only)
    tau: OutputPort  # (n) [N m]
    torque_bound: float
    joint_torque_bound: list[float]
    model: object  # the controller's own MultibodyPlant (kept alive: blocks may hold it)
    # ZeroOrderHold name -> the value it holds before its first sample (a sampled time-based reference's)
    held_initial_values: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)


def make_controller_diagram(scenario: Scenario) -> ControllerLoop:
    """The controller's side of ``scenario`` (checked unless a ``CheckedScenario``)."""
    scenario = check_scenario(scenario)
    require_discrete(scenario, "the controller process")
    clock = scenario.sampling
    model = make_loop_plant(scenario.plant, clock.period, clock.discrete_approximation)
    n = model.num_velocities()
    builder = DiagramBuilder()
    q_status = builder.AddNamedSystem("status_position", PassThrough(n))
    q_input = builder.ExportInput(q_status.get_input_port(), "q_measured")
    v_port = v_input = None
    if scenario.feedback == "state":
        v_status = builder.AddNamedSystem("status_velocity", PassThrough(n))
        v_input = builder.ExportInput(v_status.get_input_port(), "v_measured")
        v_port = v_status.get_output_port()
    q_port = q_status.get_output_port()
    reference = add_loop_reference(scenario=scenario, builder=builder, num_joints=n)
    controller = add_controller_parts(scenario=scenario, builder=builder, model=model,
                                      measured=Measured(q=q_port, v=v_port), reference=reference)
    # The command filter, where the scenario has one, is the controller's: the arm applies what it is sent.
    commanded = add_torque_filter(config=scenario.torque_filter, builder=builder, tau=controller.tau,
                                  sample_period=clock.period)
    tau = builder.ExportOutput(commanded, "tau")
    sources = {"q_measured": q_port, "q_desired": reference.q_desired, "v_desired": reference.v_desired,
               "tau": controller.tau, **controller.signals}
    logger, logged_rows = log_signals(builder, sources, None)
    diagram = builder.Build()
    diagram.set_name("afofc_controller")
    bounds = np.asarray(controller.torque_bound, dtype=float)
    return ControllerLoop(diagram, logger, logged_rows, scenario, n, diagram.get_input_port(q_input),
                          None if v_input is None else diagram.get_input_port(v_input), diagram.get_output_port(tau),
                          float(bounds.max()), bounds.tolist(), model,
                          {**reference.held_initial_values, **controller.held_initial_values})
