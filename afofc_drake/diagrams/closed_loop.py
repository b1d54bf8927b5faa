"""The Theorem 1 (state feedback) and Theorem 2 (output feedback) loops around the arm.

    reference ─► x_d = (q_d, q_d')                 (its state output port)
    plant ─► position_sensor ─► [encoder (+ encoder_noise)] ─► q
    e1 = q_d - q                                   (position_error, MatrixGain)
    e  = (e1, q_d' - q')        state feedback     (velocity_sensor, velocity_error, error_state)
    e  = e_hat = observer(e1)   output feedback    (observer, eq. 13)
    s  = phi_g0 B^T P e                            (sliding_gain, MatrixGain)
    x  = (q, q_d' - e2)                            (fuzzy_input, MatrixGain): (q, q') or (q, v_hat)
    tau = clip(tau_d(x) + tau_s(s), -S, S)         (fuzzy_controller, robust_term, torque_sum, saturation)
    plant actuation = tau [+ d]                    (disturbance, disturbed_torque)

The two loops differ only in where e comes from (``feedback``). Under output feedback nothing
reads the plant's velocity.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    Gain,
    LogVectorOutput,
    MatrixGain,
    Multiplexer,
    RandomSource,
    Saturation,
    Sine,
    VectorLogSink,
)

from afofc_drake.fuzzy import paper_basis
from afofc_drake.models.robots import make_plant
from afofc_drake.scenario import Scenario, validate_scenario
from afofc_drake.systems import AdaptiveFuzzyController, HighGainObserver, RobustAdaptiveTerm, SquareWaveReference
from afofc_drake.systems.encoder import Encoder
from afofc_drake.systems.parameter_monitor import ParameterMonitor
from afofc_drake.systems.sliding_gain import sliding_gain_matrix

# Logger name -> what it records (all at scenario.log_period).
LOGGED_SIGNALS = {
    "state": "plant state (q [rad], q' [rad/s])",
    "q_measured": "q as the controller reads it [rad]",
    "q_desired": "[rad]", "v_desired": "[rad/s]",
    "e_used": "the error the controller uses: e (state feedback) or e_hat (output feedback)",
    "fuzzy_input": "x = (q, q_d' - e2) [rad, rad/s]",
    "tau": "saturated torque [N m]", "tau_d": "fuzzy torque [N m]", "tau_s": "robust torque [N m]",
    "theta_s": "[N m]", "theta_summary": "(||Theta||, min Theta, max Theta) [N m]",
}


@dataclasses.dataclass
class ClosedLoop:
    """A built loop: the diagram, its logger per signal name, and the blocks a caller may need."""

    diagram: Diagram
    loggers: dict[str, VectorLogSink]  # signal name -> logger (see LOGGED_SIGNALS)
    feedback: str  # "state" or "output"
    torque_bound: float  # [N m] S = S1 + S2
    num_joints: int

    def subsystem(self, name: str):
        return self.diagram.GetSubsystemByName(name)


def make_closed_loop_diagram(scenario: Scenario, feedback: str | None = None) -> ClosedLoop:
    """Build the loop of ``scenario`` (``feedback`` overrides ``scenario.feedback``)."""
    if feedback is not None:
        scenario = dataclasses.replace(scenario, feedback=feedback)
    validate_scenario(scenario)
    n = scenario.num_joints
    I, Z = np.eye(n), np.zeros((n, n))
    builder = DiagramBuilder()
    add = builder.AddNamedSystem

    plant = add("plant", make_plant(scenario.plant))
    reference = add("reference", SquareWaveReference(scenario.reference, n))

    # Measured position: the plant's q, optionally through a sampled quantising encoder plus noise.
    position_sensor = add("position_sensor", MatrixGain(np.hstack([I, Z])))
    builder.Connect(plant.get_state_output_port(), position_sensor.get_input_port())
    q_port = position_sensor.get_output_port()
    enc = scenario.encoder
    if not enc.ideal:
        encoder = add("encoder", Encoder(n, enc.counts_per_rev, enc.sample_period))
        builder.Connect(q_port, encoder.get_input_port())
        q_port = encoder.get_output_port()
        if enc.noise_std > 0:
            noise = add("encoder_noise", RandomSource(RandomDistribution.kGaussian, n, enc.sample_period))
            noise_gain = add("encoder_noise_gain", Gain(enc.noise_std, n))
            noisy = add("noisy_position", Adder(2, n))
            builder.Connect(noise.get_output_port(), noise_gain.get_input_port())
            builder.Connect(q_port, noisy.get_input_port(0))
            builder.Connect(noise_gain.get_output_port(), noisy.get_input_port(1))
            q_port = noisy.get_output_port()

    # The controller reads the reference's state port x_d = (q_d, q_d'), a C++ port.
    x_desired = reference.GetOutputPort("x_desired")
    desired_and_measured = add("position_error_inputs", Multiplexer([2 * n, n]))
    builder.Connect(x_desired, desired_and_measured.get_input_port(0))
    builder.Connect(q_port, desired_and_measured.get_input_port(1))
    position_error = add("position_error", MatrixGain(np.hstack([I, Z, -I])))
    builder.Connect(desired_and_measured.get_output_port(), position_error.get_input_port())

    if scenario.feedback == "state":
        velocity_sensor = add("velocity_sensor", MatrixGain(np.hstack([Z, I])))
        builder.Connect(plant.get_state_output_port(), velocity_sensor.get_input_port())
        velocity_inputs = add("velocity_error_inputs", Multiplexer([2 * n, n]))
        builder.Connect(x_desired, velocity_inputs.get_input_port(0))
        builder.Connect(velocity_sensor.get_output_port(), velocity_inputs.get_input_port(1))
        velocity_error = add("velocity_error", MatrixGain(np.hstack([Z, I, -I])))
        builder.Connect(velocity_inputs.get_output_port(), velocity_error.get_input_port())
        error_state = add("error_state", Multiplexer([n, n]))
        builder.Connect(position_error.get_output_port(), error_state.get_input_port(0))
        builder.Connect(velocity_error.get_output_port(), error_state.get_input_port(1))
        e_port = error_state.get_output_port()
    else:
        observer = add("observer", HighGainObserver(scenario.observer, n))
        builder.Connect(position_error.get_output_port(), observer.get_input_port())
        e_port = observer.GetOutputPort("e_hat")

    g = scenario.gains
    sliding = add("sliding_gain", MatrixGain(sliding_gain_matrix(np.diag(g.KP), np.diag(g.KD), np.diag(g.Q), g.phi_g0)))
    builder.Connect(e_port, sliding.get_input_port())

    # x = (q, q_d' - e2): (q, q') under state feedback, (q, v_hat) under output feedback.
    fuzzy_input_signals = add("fuzzy_input_signals", Multiplexer([n, 2 * n, 2 * n]))
    builder.Connect(q_port, fuzzy_input_signals.get_input_port(0))
    builder.Connect(x_desired, fuzzy_input_signals.get_input_port(1))
    builder.Connect(e_port, fuzzy_input_signals.get_input_port(2))
    fuzzy_input = add("fuzzy_input", MatrixGain(np.block([[I, Z, Z, Z, Z], [Z, Z, I, Z, -I]])))
    builder.Connect(fuzzy_input_signals.get_output_port(), fuzzy_input.get_input_port())

    basis = paper_basis(n)
    controller = add("fuzzy_controller", AdaptiveFuzzyController(basis, scenario.fuzzy, n))
    robust = add("robust_term", RobustAdaptiveTerm(scenario.robust, n))
    builder.Connect(fuzzy_input.get_output_port(), controller.GetInputPort("x"))
    builder.Connect(sliding.get_output_port(), controller.GetInputPort("s"))
    builder.Connect(sliding.get_output_port(), robust.GetInputPort("s"))

    torque_sum = add("torque_sum", Adder(2, n))
    builder.Connect(controller.GetOutputPort("tau_d"), torque_sum.get_input_port(0))
    builder.Connect(robust.GetOutputPort("tau_s"), torque_sum.get_input_port(1))
    bound = scenario.fuzzy.torque_bound() + scenario.robust.torque_bound()  # S = S1 + S2, eq. (17)
    saturation = add("saturation", Saturation(np.full(n, -bound), np.full(n, bound)))
    builder.Connect(torque_sum.get_output_port(), saturation.get_input_port())

    d = scenario.disturbance
    if d.kind == "none":
        builder.Connect(saturation.get_output_port(), plant.get_actuation_input_port())
    else:
        if d.kind == "constant":
            source = add("disturbance", ConstantVectorSource(np.asarray(d.amplitude, dtype=float)))
        else:
            source = add("disturbance", Sine(np.asarray(d.amplitude, dtype=float), np.full(n, d.frequency),
                                             np.full(n, d.phase)))
        disturbed = add("disturbed_torque", Adder(2, n))
        builder.Connect(saturation.get_output_port(), disturbed.get_input_port(0))
        builder.Connect(source.get_output_port(0), disturbed.get_input_port(1))
        builder.Connect(disturbed.get_output_port(), plant.get_actuation_input_port())

    monitor = add("theta_monitor", ParameterMonitor(basis.num_rules * n))
    builder.Connect(controller.GetOutputPort("theta"), monitor.get_input_port())

    period = scenario.log_period
    sources = {
        "state": plant.get_state_output_port(),
        "q_measured": q_port,
        "q_desired": reference.GetOutputPort("q_desired"),
        "v_desired": reference.GetOutputPort("v_desired"),
        "e_used": e_port,
        "fuzzy_input": fuzzy_input.get_output_port(),
        "tau": saturation.get_output_port(),
        "tau_d": controller.GetOutputPort("tau_d"),
        "tau_s": robust.GetOutputPort("tau_s"),
        "theta_s": robust.GetOutputPort("theta_s"),
        "theta_summary": monitor.get_output_port(),
    }
    assert sources.keys() == LOGGED_SIGNALS.keys()
    loggers = {}
    for name, port in sources.items():
        logger = LogVectorOutput(port, builder, publish_period=period)
        logger.set_name(f"log_{name}")
        loggers[name] = logger
    diagram = builder.Build()
    diagram.set_name(f"afofc_{scenario.feedback}_feedback")
    return ClosedLoop(diagram, loggers, scenario.feedback, bound, n)


def make_state_feedback_diagram(scenario: Scenario) -> ClosedLoop:
    """Theorem 1: the controller reads the true e = (q_d - q, q_d' - q')."""
    return make_closed_loop_diagram(scenario, feedback="state")


def make_output_feedback_diagram(scenario: Scenario) -> ClosedLoop:
    """Theorem 2: the controller reads e_hat from the high-gain observer, driven by q only."""
    return make_closed_loop_diagram(scenario, feedback="output")
