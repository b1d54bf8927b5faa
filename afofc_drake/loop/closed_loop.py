"""The Theorem 1 (state feedback) and Theorem 2 (output feedback) loops, composed of parts:

    reference ──► controller slot ──► actuation (limit, disturbance) ──► plant ──► sensing ──┐
        ▲              ▲                                                                    │
        └──────────────┴──────────── measured q (and the plant's v for state feedback) ◄────┘

    reference   diagrams/references/: scenario.reference's variant, x_d = (q_d, q_d') and q_d''
    plant       diagrams/plant.py: the scenario's arm, at rest at the home posture
    sensing     diagrams/sensing.py: position_sensor [, encoder (+ noise)] -> q
    error       diagrams/controllers/slot.py: e measured (state feedback) or e_hat of the observer (output)
    controller  diagrams/controllers/: the slot's contract (slot.py) and scenario.controller's variant
                (one file each: fuzzy.py, pd.py, computed_torque.py, slotine_li.py, python.py)
    driver      diagrams/drivers/chain.py: scenario.driver's behaviours (!Iiwa, !Panda: gravity compensation, rate
                limit, low-pass, lost commands, expiry, brake) between the controller's torque and the actuation,
                the same blocks as the arm's (loop/arm.py); none for !Direct, the default
    actuation   diagrams/actuation.py: [actuator_limit] [+ disturbance] -> plant (whose own friction is the
                plant's part)

The two loops differ only in where the controller's e comes from (``feedback``). Under output
feedback nothing reads the plant's velocity: the slot is given no velocity port. The observer belongs to
the loop, not to one controller, so every controller of an output-feedback loop reads the same e_hat.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, OutputPort, TriggerType
from pydrake.systems.primitives import (
    LogVectorOutput,
    MatrixGain,
    Multiplexer,
    Saturation,
    VectorLogSink,
    ZeroOrderHold,
)

from afofc_drake.diagrams.actuation import actuator_limits, add_actuation
from afofc_drake.diagrams.controllers import ControllerInputs, ControllerOutputs, add_controller
from afofc_drake.diagrams.controllers.slot import ErrorSignals, ErrorSource
from afofc_drake.diagrams.drivers import DriverBehaviours, DriverChain, add_driver_chain
from afofc_drake.diagrams.plant import add_plant
from afofc_drake.diagrams.references import ReferencePorts, add_reference
from afofc_drake.diagrams.sensing import add_sensing
from afofc_drake.diagrams.torque_filter import add_torque_filter
from afofc_drake.models.plant_config import make_loop_plant, plant_effort_limits
from afofc_drake.scenario import CheckedScenario, Scenario, check_scenario
from afofc_drake.systems.law_with_state import set_held_values

# Signal name -> what it records (all at scenario.log_period, by one logger). The first five exist in every loop;
# the rest are the fuzzy controller's (another occupant logs what it names).
LOGGED_SIGNALS = {
    "state": "plant state (q [rad], q' [rad/s])",
    "q_measured": "q as the controller reads it [rad]",
    "q_desired": "[rad]", "v_desired": "[rad/s]",
    "tau": "the controller's torque [N m] (saturated, and scaled per joint when joint_scale is set)",
    "tau_applied": "the torque the plant receives [N m]: after the actuator limit, plus the disturbance "
                   "(logged only when the actuation part has either)",
    "e_used": "the error the controller uses: e (state feedback) or e_hat (output feedback)",
    "fuzzy_input": "x = (q, q_d' - e2) [rad, rad/s]",
    "tau_d": "fuzzy torque [N m] (before the joint scale)", "tau_s": "robust torque [N m] (before the joint scale)",
    "theta_s": "[N m]", "theta_summary": "(||Theta||, min Theta, max Theta) [N m]",
}
# A sampled loop (sampling.period h > 0) has a second logger, "torque_log": the torque the plant receives (tau_applied
# where the loop has one, else tau) at every tick h, whatever log_period is, for the smoothness metrics (arrays
# t_tick, tau_tick). Its publish events fall on the ticks the loop steps at already: no number changes. A continuous
# loop has none (a periodic logger would add step boundaries): its metrics read the regular log.


class LoggedDiagram:
    """What every built diagram of the loop offers (the in-process loop, the arm and the controller process): its
    blocks by name, its logger's signals, and its holds' initial values. Needs ``diagram``, ``logger``,
    ``logged_rows`` and ``held_initial_values``."""

    torque_logger = None  # a logger of the applied torque at every tick, where the diagram has one (ClosedLoop)

    def subsystem(self, name: str):
        return self.diagram.GetSubsystemByName(name)

    def signal_logs(self, root_context) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """(sample times (T) [s], signal name -> its samples (T, size)), as logged so far in ``root_context``."""
        log = self.logger.FindLog(root_context)
        data = log.data()
        return log.sample_times(), {name: data[rows].T for name, rows in self.logged_rows.items()}

    def set_initial_values(self, root_context) -> None:
        """Give every hold its initial value in ``root_context`` (a ZeroOrderHold takes it from the context, not
        from its constructor): those of ``held_initial_values``, and those of every block with its own
        ``set_initial_values`` (the sampled controller blocks, whose state is a hold)."""
        set_held_values(self.diagram, self.held_initial_values, root_context)
        for system in self.diagram.GetSystems():
            if hasattr(system, "set_initial_values"):
                system.set_initial_values(root_context)


@dataclasses.dataclass
class ClosedLoop(LoggedDiagram):
    """A built loop: the diagram, its logger and where each signal sits in it, and the blocks a caller may need."""

    diagram: Diagram
    logger: VectorLogSink  # "log": every signal of LOGGED_SIGNALS the loop has, stacked (``logged_rows``)
    logged_rows: dict[str, slice]  # signal name -> its rows in the logger's data
    feedback: str  # "state" or "output"
    torque_bound: float  # [N m] the largest per-joint bound the controller keeps (S = S1 + S2 for fuzzy)
    num_joints: int
    joint_torque_bound: list[float] = dataclasses.field(default_factory=list)  # [N m] per joint
    # ZeroOrderHold name -> the value it holds before its first sample (Drake's default is zero)
    held_initial_values: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)
    scenario: Scenario | None = None  # the scenario it was built from (simulate runs it for scenario.duration)
    torque_logger: VectorLogSink | None = None  # "torque_log": the applied torque at every tick (sampled loops)
    driver: DriverChain | None = None  # the driver's blocks (None: !Direct, the torque unchanged)


@dataclasses.dataclass
class Measured:
    """What the controller reads of the arm."""

    q: OutputPort  # (n) [rad] measured q
    v: OutputPort | None  # (n) [rad/s] the plant's q', sampled: state feedback only


@dataclasses.dataclass
class ArmParts:
    """The arm's side of a loop: the plant, its sensing and (state feedback) its sampled velocity."""

    plant: object  # MultibodyPlant
    torque_input: object  # InputPort (n) [N m]: the torque the plant receives, in velocity order
    state: OutputPort  # (2n) the plant's (q, q')
    measured: Measured
    held_initial_values: dict[str, np.ndarray]


def add_arm_parts(*, scenario: Scenario, builder: DiagramBuilder) -> ArmParts:
    """The plant (continuous, or discrete on the controller's clock) with its own friction, its sensing and, under
    state feedback, its sampled velocity: the blocks a controller reads from, shared by the in-process loop and
    the arm process."""
    clock = scenario.sampling
    added = add_plant(config=scenario.plant, builder=builder, home=scenario.home, friction=scenario.friction,
                      time_step=clock.period if clock.plant == "discrete" else 0.0,
                      approximation=clock.discrete_approximation)
    plant = added.plant
    n = plant.num_velocities()
    h = clock.period
    state = plant.get_state_output_port()
    # A discrete plant's state changes only at its steps, on the controller's ticks, and is held in between: it is
    # read directly, where a hold of it would sample it before the step of its own tick.
    held_by_plant = clock.plant == "discrete"
    q_port, held_initial_values = add_sensing(config=scenario.encoder, builder=builder, state=state, q0=scenario.home,
                                              sample_period=h, held_by_plant=held_by_plant)
    v_port = None
    if scenario.feedback == "state":
        velocity_sensor = builder.AddNamedSystem("velocity_sensor",
                                                 MatrixGain(np.hstack([np.zeros((n, n)), np.eye(n)])))
        builder.Connect(state, velocity_sensor.get_input_port())
        v_port = held(builder, "velocity_sample", velocity_sensor.get_output_port(), 0.0 if held_by_plant else h)
    return ArmParts(plant=plant, torque_input=added.torque_input, state=state, measured=Measured(q=q_port, v=v_port),
                    held_initial_values=held_initial_values)


def add_loop_reference(*, scenario: Scenario, builder: DiagramBuilder, num_joints: int) -> ReferencePorts:
    """The scenario's reference (``diagrams.references``: the one place a loop builds it), its ports x_desired,
    a_desired (read by the controller) and q_desired, v_desired (read by the loggers). Sampled, it is exact at
    every tick and held, so the controller reads it directly."""
    h = scenario.sampling.period
    # A discrete plant reads its torque before the tick's updates, so what feeds it gives this tick's values then
    # (docs: the tick's order).
    discrete = h > 0 and scenario.sampling.plant == "discrete"
    return add_reference(config=scenario.reference, builder=builder, num_joints=num_joints, sample_period=h,
                         read_before_update=discrete, log_period=scenario.log_period, plant_config=scenario.plant)


def add_controller_parts(*, scenario: CheckedScenario, builder: DiagramBuilder, model, measured: Measured,
                         reference: ReferencePorts) -> ControllerOutputs:
    """The error source (measured e, or the observer's e_hat) and the controller slot's occupant, reading the
    ``measured`` q (and v), and the reference's x_desired, a C++ port. ``model`` is the plant the controller may use
    for its sizing; it need not be in ``builder`` (the controller process has no plant)."""
    n = model.num_velocities()
    h = scenario.sampling.period
    x_desired = reference.x_desired
    error = ErrorSource(observer=scenario.observer, builder=builder, feedback=scenario.feedback,
                        signals=ErrorSignals(q=measured.q, x_desired=x_desired, v=measured.v), sample_period=h)
    inputs = ControllerInputs(q=measured.q, x_desired=x_desired, a_desired=reference.a_desired, error=error,
                              v=measured.v, feedback=scenario.feedback, plant=model, plant_config=scenario.plant,
                              home=scenario.home, reference=scenario.reference,
                              effort_limits=plant_effort_limits(scenario.plant), sample_period=h, num_joints=n)
    return add_controller(config=scenario.controller, builder=builder, inputs=inputs,
                          slot_builder=scenario.slot_builder)


def make_closed_loop_diagram(scenario: Scenario, feedback: str | None = None) -> ClosedLoop:
    """Build the loop of ``scenario`` (``feedback`` overrides ``scenario.feedback``). A ``CheckedScenario`` is built
    as it is; a plain ``Scenario`` is checked first, so that a bad field is an InputError before any block is
    added. ``ClosedLoop.scenario`` is the (checked) scenario it was built from."""
    if feedback is not None and feedback != scenario.feedback:
        scenario = dataclasses.replace(scenario, feedback=feedback)  # a CheckedScenario's replace checks it
    scenario = check_scenario(scenario)
    builder = DiagramBuilder()
    arm = add_arm_parts(scenario=scenario, builder=builder)
    n = arm.plant.num_velocities()
    reference = add_loop_reference(scenario=scenario, builder=builder, num_joints=n)
    controller = add_controller_parts(scenario=scenario, builder=builder, model=arm.plant, measured=arm.measured,
                                      reference=reference)
    # The tau itself when the filter is off.
    commanded = add_torque_filter(config=scenario.torque_filter, builder=builder, tau=controller.tau,
                                  sample_period=scenario.sampling.period)
    driver = add_loop_driver(scenario=scenario, builder=builder, tau=commanded, state=arm.state, in_arm=False)
    if driver is not None:
        commanded = driver.torque
    applied = add_actuation(config=scenario.actuation, disturbance=scenario.disturbance, builder=builder,
                            plant_config=scenario.plant, tau=commanded, plant_torque=arm.torque_input)

    sources = {
        "state": arm.state,
        "q_measured": arm.measured.q,
        "q_desired": reference.q_desired,
        "v_desired": reference.v_desired,
        "tau": controller.tau,
        **controller.signals,
    }
    if applied is not controller.tau:  # an actuator limit or a disturbance sits between
        sources["tau_applied"] = applied
    logger, logged_rows = log_signals(builder, sources, scenario.log_period)
    torque_logger = None
    if scenario.sampling.period > 0:  # the torque at every tick, whatever the log period (the smoothness metrics)
        torque_logger = LogVectorOutput(applied, builder, publish_period=scenario.sampling.period)
        torque_logger.set_name("torque_log")
    diagram = builder.Build()
    diagram.set_name(f"afofc_{scenario.feedback}_feedback")
    bounds = np.asarray(controller.torque_bound, dtype=float)
    return ClosedLoop(diagram, logger, logged_rows, scenario.feedback, float(bounds.max()), n, bounds.tolist(),
                      {**arm.held_initial_values, **reference.held_initial_values, **controller.held_initial_values},
                      scenario, torque_logger, driver)


def add_loop_driver(*, scenario: CheckedScenario, builder: DiagramBuilder, tau: OutputPort, state: OutputPort,
                    in_arm: bool) -> DriverChain | None:
    """The scenario's driver chain (``diagrams.drivers.add_driver_chain``) fed by ``tau``, with its own model of
    the plant for the gravity compensation: the one place the in-process loop and the arm build it. In process
    the command is first clamped at ``command_limits`` (block ``driver_command_clamp``), as the arm clamps each
    command it receives: the driver's filter and rate limit then see the same command on both sides."""
    config = scenario.driver
    model = make_loop_plant(scenario.plant) if config.gravity_compensation else None
    if not in_arm and isinstance(config, DriverBehaviours):
        limit = command_limits(scenario)
        if np.any(np.isfinite(limit)):
            clamp = builder.AddNamedSystem("driver_command_clamp", Saturation(-limit, limit))
            builder.Connect(tau, clamp.get_input_port())
            tau = clamp.get_output_port()
    return add_driver_chain(config=config, builder=builder, tau=tau, state=state, period=scenario.sampling.period,
                            duration=scenario.duration, gravity_model=model, in_arm=in_arm)


def command_limits(scenario: Scenario) -> np.ndarray:
    """(n) [N m] the clamp of every command the driver receives (inf: none): the actuator limit where the
    actuation has one, and the model file's effort limits."""
    limits = actuator_limits(scenario.actuation, scenario.plant)
    effort = plant_effort_limits(scenario.plant)
    return np.asarray(effort if limits is None else np.minimum(limits, effort), dtype=float)


def log_signals(builder: DiagramBuilder, sources: dict, period: float | None) -> tuple[VectorLogSink, dict[str, slice]]:
    """One logger ("log") of every source port, stacked by a Multiplexer ("logged_signals"): one periodic event a
    publish instead of one a signal (each leaf's events cost a little at every tick of a discrete loop).
    ``period`` None: a logger that records only when forced (``ForcedPublish``), as a process whose inputs arrive
    between its steps calls it once they have."""
    unknown = set(sources) - set(LOGGED_SIGNALS)
    assert not unknown, f"signals without a LOGGED_SIGNALS entry: {unknown}"
    sizes = [port.size() for port in sources.values()]
    stack = builder.AddNamedSystem("logged_signals", Multiplexer(sizes))
    for i, port in enumerate(sources.values()):
        builder.Connect(port, stack.get_input_port(i))
    if period is None:
        logger = LogVectorOutput(stack.get_output_port(), builder, publish_triggers={TriggerType.kForced})
    else:
        logger = LogVectorOutput(stack.get_output_port(), builder, publish_period=period)
    logger.set_name("log")
    ends = np.cumsum(sizes)
    return logger, {name: slice(end - size, end) for name, size, end in zip(sources, sizes, ends)}


def held(builder: DiagramBuilder, name: str, port, period: float):
    """``port`` itself for a continuous controller; sampled every ``period`` and held (ZeroOrderHold) otherwise."""
    if period == 0:
        return port
    hold = builder.AddNamedSystem(name, ZeroOrderHold(period, port.size()))
    builder.Connect(port, hold.get_input_port())
    return hold.get_output_port()


def make_state_feedback_diagram(scenario: Scenario) -> ClosedLoop:
    """Theorem 1: the controller reads the true e = (q_d - q, q_d' - q')."""
    return make_closed_loop_diagram(scenario, feedback="state")


def make_output_feedback_diagram(scenario: Scenario) -> ClosedLoop:
    """Theorem 2: the controller reads e_hat from the high-gain observer, driven by q only."""
    return make_closed_loop_diagram(scenario, feedback="output")
