"""The controller slot: what every controller reads and writes, and the tracking-error source that the
Theorem 1 and Theorem 2 loops differ in. The variants are ``controllers.ControllerConfig``.

Contract of a controller's builder, ``add_<name>(*, config, builder, inputs) -> ControllerOutputs``, where
``config`` is its own variant of ``controller:``:
reads ``inputs.q`` (measured q, n) [rad], ``inputs.x_desired`` = (q_d [rad], q_d' [rad/s]) (2n),
``inputs.a_desired`` = q_d'' (n) [rad/s^2], ``inputs.e`` = (e1, e2) (2n) [rad, rad/s] (measured under state
feedback, the observer's e_hat under output feedback) and, under state feedback only, ``inputs.v`` (the
plant's q', n) [rad/s]; writes ``tau`` (n) [N m]. ``add_state_estimate`` gives (q, q') or (q, v_hat).
It adds its blocks under its own names and may name further signals for the loggers.
A new controller is a new variant, never a branch in another's builder.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder, OutputPort
from pydrake.systems.primitives import MatrixGain

from afofc_drake.diagrams.concatenation import add_concatenation
from afofc_drake.diagrams.references import ReferenceConfig
from afofc_drake.systems import HighGainObserver
from afofc_drake.systems.high_gain_observer import ObserverConfig


@dataclasses.dataclass
class ControllerInputs:
    q: OutputPort  # (n) [rad] measured joint positions (after the sensing part)
    x_desired: OutputPort  # (2n) [rad, rad/s] the reference's (q_d, q_d')
    a_desired: OutputPort  # (n) [rad/s^2] the reference's q_d''
    error: ErrorSource  # builds the tracking error ``e`` where a controller first reads it
    v: OutputPort | None  # (n) [rad/s] the plant's velocity: state feedback only, None under output feedback
    feedback: str  # "state" or "output"
    plant: MultibodyPlant  # for controllers that use model knowledge (stated in their docstrings)
    plant_config: object  # the scenario's plant: slot (models.plant_config.PlantConfig), for a model of one's own
    home: np.ndarray  # (n) [rad] the home posture, where the plant and the reference start at rest
    reference: ReferenceConfig  # the reference the loop tracks, for sizing (``references.reference_envelope``)
    effort_limits: np.ndarray  # (n) [N m] the model file's effort limits (inf where none)
    sample_period: float  # [s] the controller's tick; 0 = continuous
    num_joints: int

    @property
    def e(self) -> OutputPort:
        """(2n) [rad, rad/s] the tracking error: measured (state feedback) or e_hat (output feedback), its blocks
        built at the first read (``ErrorSource.port``)."""
        return self.error.port()


@dataclasses.dataclass
class ControllerOutputs:
    tau: OutputPort  # (n) [N m] the controller's torque command
    torque_bound: np.ndarray  # (n) [N m] the bound the controller keeps on |tau_j| itself (inf: none)
    signals: dict[str, OutputPort] = dataclasses.field(default_factory=dict)  # logger name -> port
    # ZeroOrderHold name -> the value it holds before its first sample (Drake's default is zero)
    held_initial_values: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)


# Called as builder(config=..., builder=..., inputs=...) -> ControllerOutputs.
ControllerBuilder = Callable[..., ControllerOutputs]


@dataclasses.dataclass
class ErrorSignals:
    """What the tracking error is computed from."""

    q: OutputPort  # (n) [rad] measured joint positions
    x_desired: OutputPort  # (2n) [rad, rad/s] the reference's (q_d, q_d')
    v: OutputPort | None  # (n) [rad/s] the plant's velocity: state feedback only


@dataclasses.dataclass
class ErrorSource:
    """The loop's tracking error, built (``add_error_source``) where a controller first reads it (``port``), once: a
    controller that folds the sampled observer into its own call (``!Fuzzy``, fused, h > 0) reads ``observer`` and
    never the port, and the loop then has no observer block (whose update would cost a tick's event)."""

    observer: ObserverConfig
    builder: DiagramBuilder
    feedback: str  # "state" or "output"
    signals: ErrorSignals
    sample_period: float = 0.0  # [s]
    _port: OutputPort | None = None

    def port(self) -> OutputPort:
        if self._port is None:
            self._port = add_error_source(observer=self.observer, builder=self.builder, feedback=self.feedback,
                                          signals=self.signals, sample_period=self.sample_period)
        return self._port

    @property
    def built(self) -> bool:
        return self._port is not None


def add_error_source(*, observer: ObserverConfig, builder: DiagramBuilder, feedback: str, signals: ErrorSignals,
                     sample_period: float = 0.0) -> OutputPort:
    """e = (e1, e2) (2n) [rad, rad/s]: measured under state feedback, e_hat of the ``observer`` under output.

    Blocks: ``position_error_inputs``, ``position_error`` (e1 = q_d - q); then ``velocity_error_inputs``,
    ``velocity_error``, ``error_state`` (e2 = q_d' - q') for state feedback, or ``observer`` (eq. 13), which
    every controller of an output-feedback loop reads.
    """
    q, x_desired, v = signals.q, signals.x_desired, signals.v
    n = q.size()
    I, Z = np.eye(n), np.zeros((n, n))
    add = builder.AddNamedSystem
    desired_and_measured = add_concatenation(builder=builder, name="position_error_inputs", sizes=[2 * n, n])
    builder.Connect(x_desired, desired_and_measured.get_input_port(0))
    builder.Connect(q, desired_and_measured.get_input_port(1))
    position_error = add("position_error", MatrixGain(np.hstack([I, Z, -I])))
    builder.Connect(desired_and_measured.get_output_port(), position_error.get_input_port())
    if feedback == "output":
        estimator = add("observer", HighGainObserver(observer, n, sample_period=sample_period))
        builder.Connect(position_error.get_output_port(), estimator.get_input_port())
        return estimator.GetOutputPort("e_hat")
    if v is None:
        raise ValueError("state feedback needs the plant's velocity port")
    velocity_inputs = add_concatenation(builder=builder, name="velocity_error_inputs", sizes=[2 * n, n])
    builder.Connect(x_desired, velocity_inputs.get_input_port(0))
    builder.Connect(v, velocity_inputs.get_input_port(1))
    velocity_error = add("velocity_error", MatrixGain(np.hstack([Z, I, -I])))
    builder.Connect(velocity_inputs.get_output_port(), velocity_error.get_input_port())
    error_state = add_concatenation(builder=builder, name="error_state", sizes=[n, n])
    builder.Connect(position_error.get_output_port(), error_state.get_input_port(0))
    builder.Connect(velocity_error.get_output_port(), error_state.get_input_port(1))
    return error_state.get_output_port()


def add_velocity_from_error(*, builder: DiagramBuilder, inputs: ControllerInputs, name: str,
                            signals_name: str) -> OutputPort:
    """(q, q_d' - e2) (2n) from the slot's error e = (e1, e2): (q, q') for the measured e, (q, v_hat) for e_hat.

    Blocks ``signals_name`` (a concatenation of q, x_desired, e) and ``name`` (MatrixGain)."""
    n = inputs.num_joints
    I, Z = np.eye(n), np.zeros((n, n))
    signals = add_concatenation(builder=builder, name=signals_name, sizes=[n, 2 * n, 2 * n])
    builder.Connect(inputs.q, signals.get_input_port(0))
    builder.Connect(inputs.x_desired, signals.get_input_port(1))
    builder.Connect(inputs.e, signals.get_input_port(2))
    estimate = builder.AddNamedSystem(name, MatrixGain(np.block([[I, Z, Z, Z, Z], [Z, Z, I, Z, -I]])))
    builder.Connect(signals.get_output_port(), estimate.get_input_port())
    return estimate.get_output_port()


def add_state_estimate(*, builder: DiagramBuilder, inputs: ControllerInputs) -> OutputPort:
    """(q, q') under state feedback, (q, v_hat) with v_hat = q_d' - e2_hat under output feedback (2n).

    Blocks: ``measured_state`` (``add_concatenation``), or ``velocity_estimate_inputs`` and
    ``velocity_estimate`` (``add_velocity_from_error``).
    """
    n = inputs.num_joints
    if inputs.feedback == "state":
        state = add_concatenation(builder=builder, name="measured_state", sizes=[n, n])
        builder.Connect(inputs.q, state.get_input_port(0))
        builder.Connect(inputs.v, state.get_input_port(1))
        return state.get_output_port()
    return add_velocity_from_error(builder=builder, inputs=inputs, name="velocity_estimate",
                                   signals_name="velocity_estimate_inputs")
