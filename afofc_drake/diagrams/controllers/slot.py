"""The controller slot: what every occupant reads and writes, and the tracking-error source that
the Theorem 1 and Theorem 2 loops differ in. The table of occupants is ``controllers.CONTROLLERS``.

Contract of an occupant, ``add_<name>(builder, scenario, inputs) -> ControllerOutputs``:
reads ``inputs.q`` (measured q, n) [rad], ``inputs.x_desired`` = (q_d [rad], q_d' [rad/s]) (2n),
``inputs.a_desired`` = q_d'' (n) [rad/s^2] and, under state feedback only, ``inputs.v`` (the plant's
q', n) [rad/s]; writes ``tau`` (n) [N m]. ``add_state_estimate`` gives (q, q') or (q, v_hat).
It adds its blocks under its own names and may name further signals for the loggers.
A new controller is a new entry of ``CONTROLLERS``, never a branch in another's builder.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder, OutputPort
from pydrake.systems.primitives import MatrixGain

from afofc_drake.diagrams.concatenation import add_concatenation
from afofc_drake.scenario import Scenario
from afofc_drake.systems import HighGainObserver


@dataclasses.dataclass
class ControllerInputs:
    q: OutputPort  # (n) [rad] measured joint positions (after the sensing part)
    x_desired: OutputPort  # (2n) [rad, rad/s] the reference's (q_d, q_d')
    a_desired: OutputPort  # (n) [rad/s^2] the reference's q_d''
    v: OutputPort | None  # (n) [rad/s] the plant's velocity: state feedback only, None under output feedback
    plant: MultibodyPlant  # for occupants that use model knowledge (stated in their docstrings)
    num_joints: int


@dataclasses.dataclass
class ControllerOutputs:
    tau: OutputPort  # (n) [N m] the controller's torque command
    torque_bound: np.ndarray  # (n) [N m] the bound the controller keeps on |tau_j| itself (inf: none)
    signals: dict[str, OutputPort] = dataclasses.field(default_factory=dict)  # logger name -> port


ControllerBuilder = Callable[[DiagramBuilder, Scenario, ControllerInputs], ControllerOutputs]


def add_error_source(builder: DiagramBuilder, scenario: Scenario, inputs: ControllerInputs) -> OutputPort:
    """e = (e1, e2) (2n) [rad, rad/s]: measured under state feedback, e_hat of the observer under output.

    Blocks: ``position_error_inputs``, ``position_error`` (e1 = q_d - q); then ``velocity_error_inputs``,
    ``velocity_error``, ``error_state`` (e2 = q_d' - q') for state feedback, or ``observer`` (eq. 13).
    """
    n = inputs.num_joints
    I, Z = np.eye(n), np.zeros((n, n))
    add = builder.AddNamedSystem
    desired_and_measured = add_concatenation(builder, "position_error_inputs", [2 * n, n])
    builder.Connect(inputs.x_desired, desired_and_measured.get_input_port(0))
    builder.Connect(inputs.q, desired_and_measured.get_input_port(1))
    position_error = add("position_error", MatrixGain(np.hstack([I, Z, -I])))
    builder.Connect(desired_and_measured.get_output_port(), position_error.get_input_port())
    if scenario.feedback == "output":
        observer = add("observer", HighGainObserver(scenario.observer, n, sample_period=scenario.sampling.period))
        builder.Connect(position_error.get_output_port(), observer.get_input_port())
        return observer.GetOutputPort("e_hat")
    if inputs.v is None:
        raise ValueError("state feedback needs the plant's velocity port")
    velocity_inputs = add_concatenation(builder, "velocity_error_inputs", [2 * n, n])
    builder.Connect(inputs.x_desired, velocity_inputs.get_input_port(0))
    builder.Connect(inputs.v, velocity_inputs.get_input_port(1))
    velocity_error = add("velocity_error", MatrixGain(np.hstack([Z, I, -I])))
    builder.Connect(velocity_inputs.get_output_port(), velocity_error.get_input_port())
    error_state = add_concatenation(builder, "error_state", [n, n])
    builder.Connect(position_error.get_output_port(), error_state.get_input_port(0))
    builder.Connect(velocity_error.get_output_port(), error_state.get_input_port(1))
    return error_state.get_output_port()



def add_velocity_from_error(builder: DiagramBuilder, scenario: Scenario, inputs: ControllerInputs, e: OutputPort,
                            name: str, signals_name: str) -> OutputPort:
    """(q, q_d' - e2) (2n) from an error e = (e1, e2): (q, q') for the measured e, (q, v_hat) for e_hat.

    Blocks ``signals_name`` (a multiplexer of q, x_desired, e) and ``name`` (MatrixGain)."""
    n = inputs.num_joints
    I, Z = np.eye(n), np.zeros((n, n))
    signals = add_concatenation(builder, signals_name, [n, 2 * n, 2 * n])
    builder.Connect(inputs.q, signals.get_input_port(0))
    builder.Connect(inputs.x_desired, signals.get_input_port(1))
    builder.Connect(e, signals.get_input_port(2))
    estimate = builder.AddNamedSystem(name, MatrixGain(np.block([[I, Z, Z, Z, Z], [Z, Z, I, Z, -I]])))
    builder.Connect(signals.get_output_port(), estimate.get_input_port())
    return estimate.get_output_port()


def add_state_estimate(builder: DiagramBuilder, scenario: Scenario, inputs: ControllerInputs) -> OutputPort:
    """(q, q') under state feedback, (q, v_hat) with v_hat = q_d' - e2_hat under output feedback (2n).

    Blocks: ``measured_state`` (``add_concatenation``), or the error source's, ``velocity_estimate_inputs`` and
    ``velocity_estimate`` (``add_velocity_from_error``).
    """
    n = inputs.num_joints
    if scenario.feedback == "state":
        state = add_concatenation(builder, "measured_state", [n, n])
        builder.Connect(inputs.q, state.get_input_port(0))
        builder.Connect(inputs.v, state.get_input_port(1))
        return state.get_output_port()
    e_hat = add_error_source(builder, scenario, inputs)
    return add_velocity_from_error(builder, scenario, inputs, e_hat, "velocity_estimate", "velocity_estimate_inputs")
