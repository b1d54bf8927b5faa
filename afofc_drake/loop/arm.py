"""The loop split at the process boundary, the arm's side: the simulated arm as hardware.

    LCM command ─► [the arm process validates it] ─► command_subscriber ─► command_receiver ─► driver ─┐
    LCM status  ◄── status_publisher ◄── status_sender ◄── encoder q, q', torques                     │
                                                                                                    ▼
        plant (discrete, on the controller's clock; its friction) ◄── actuation (limit, disturbance) ◄──┘

The plant, its sensing and its actuation are the in-process loop's own parts (``closed_loop.add_arm_parts``,
``diagrams.actuation``); the driver (``diagrams.drivers``) replaces the controller: its messages, then the same
chain of behaviours as the in-process loop's (``closed_loop.add_loop_driver``: the lost-command policy, expiry,
low-pass, rate limit, gravity compensation, the fault brake), whose ``arrived`` input the arm process sets at each
tick (``ArmLoop.fix_arrived``). The arm never runs the controller. It logs the reference only for its folder's
metrics (the same block the controller runs, so that its tracking error is the in-process loop's).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.lcm import DrakeLcmInterface
from pydrake.systems.framework import Diagram, DiagramBuilder, FixedInputPortValue, OutputPort
from pydrake.systems.primitives import VectorLogSink

from afofc_drake.diagrams.actuation import add_actuation
from afofc_drake.diagrams.drivers import DriverChain, DriverConfig, DriverCounts, add_driver
from afofc_drake.loop.closed_loop import (
    LoggedDiagram,
    add_arm_parts,
    add_loop_driver,
    add_loop_reference,
    command_limits,
    log_signals,
)
from afofc_drake.scenario import Scenario, check_scenario
from afofc_drake.validation import InputError


@dataclasses.dataclass
class ArmLoop(LoggedDiagram):
    """A built arm: its diagram, the blocks its process drives, its logger (forced publish only)."""

    diagram: Diagram
    logger: VectorLogSink
    logged_rows: dict[str, slice]
    scenario: Scenario
    driver: DriverConfig
    num_joints: int
    effort_limits: np.ndarray  # (n) [N m] the clamp of every command (inf: none)
    held_initial_values: dict[str, np.ndarray]
    chain: DriverChain | None = None  # the driver's behaviours (diagrams.drivers.chain)
    q_desired: OutputPort | None = None  # (n) [rad] the reference's q_d, for a live view

    @property
    def feedback(self) -> str:
        return self.scenario.feedback

    def fix_arrived(self, root_context) -> FixedInputPortValue | None:
        """The driver's ``command_arrived`` input fixed at 0 in ``root_context``: the value the arm process writes at
        each tick, in place (1: a valid command arrived; 0: the driver reuses the last, and counts); None for a
        driver without the lost-command policy (``!Direct``)."""
        if self.chain.arrived is None:
            return None
        return self.diagram.GetInputPort("command_arrived").FixValue(root_context, [0.0])

    def driver_stopped(self, root_context) -> bool:
        """Whether the driver's lost-command policy stops the arm at this tick (too many lost, or too old)."""
        return self.chain.stopped(root_context)

    def driver_counts(self, root_context) -> DriverCounts:
        return self.chain.counts(root_context)


def require_discrete(scenario: Scenario, who: str) -> None:
    s = scenario.sampling
    if not (s.period > 0 and s.plant == "discrete"):
        raise InputError(f"{who} runs the discrete form: set sampling.period (e.g. 0.001) and sampling.plant=discrete "
                         f"(got period {s.period:g}, plant {s.plant})")


def make_arm_diagram(scenario: Scenario, lcm: DrakeLcmInterface,
                     status_lcm: DrakeLcmInterface) -> ArmLoop:
    """The arm of ``scenario`` (its discrete form; checked unless a ``CheckedScenario``). ``lcm``: the bus of the
    validated commands (the arm process republishes on it each command it accepts); ``status_lcm``: where the
    status goes (the controller's bus)."""
    scenario = check_scenario(scenario)
    require_discrete(scenario, "the arm")
    builder = DiagramBuilder()
    arm = add_arm_parts(scenario=scenario, builder=builder)
    n = arm.plant.num_velocities()
    config = scenario.driver
    driver = add_driver(config=config, builder=builder, lcm=lcm, status_lcm=status_lcm, num_joints=n)
    chain = add_loop_driver(scenario=scenario, builder=builder, tau=driver.commanded_torque, state=arm.state,
                            in_arm=True)
    builder.ExportInput(chain.fault, "fault")
    if chain.arrived is not None:
        builder.ExportInput(chain.arrived, "command_arrived")
    tau = chain.torque
    applied = add_actuation(config=scenario.actuation, disturbance=scenario.disturbance, builder=builder,
                            plant_config=scenario.plant, tau=tau, plant_torque=arm.torque_input)
    measured = arm.measured
    signals = {"position_measured": measured.q, "torque_commanded": driver.commanded_torque,
               "torque_measured": applied,
               "velocity": measured.v if measured.v is not None else _velocity(builder, arm.state, n)}
    for name, port in signals.items():
        for status_input in driver.status_inputs[name]:
            builder.Connect(port, status_input)
    reference = add_loop_reference(scenario=scenario, builder=builder, num_joints=n)
    sources = {"state": arm.state, "q_measured": measured.q, "q_desired": reference.q_desired,
               "v_desired": reference.v_desired, "tau": driver.commanded_torque,
               "tau_applied": applied}
    logger, logged_rows = log_signals(builder, sources, None)
    diagram = builder.Build()
    diagram.set_name("afofc_arm")
    return ArmLoop(diagram, logger, logged_rows, scenario, config, n, command_limits(scenario),
                   {**arm.held_initial_values, **reference.held_initial_values}, chain, reference.q_desired)


def _velocity(builder: DiagramBuilder, state, n: int):
    """The plant's q' (the status' velocity under output feedback, where no controller block reads it)."""
    from pydrake.systems.primitives import MatrixGain

    gain = builder.AddNamedSystem("status_velocity", MatrixGain(np.hstack([np.zeros((n, n)), np.eye(n)])))
    builder.Connect(state, gain.get_input_port())
    return gain.get_output_port()
