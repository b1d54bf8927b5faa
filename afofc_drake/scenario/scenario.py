"""Scenarios: every number a run depends on, in one typed tree loaded from YAML.

Loaded with ``pydrake.common.yaml.yaml_load_typed``; the presets live in
``afofc_drake/scenario/presets/*.yaml``, and a user's own YAML file works the same way (fields it leaves
out keep the defaults below, which are the paper's Section V values). ``check_scenario`` checks every field,
naming it, before any diagram is built or simulation started: each part's config checks itself
(``validate(context)``, beside its builder), and this module keeps the rules of the scenario's own fields. What
it returns, a ``CheckedScenario``, is the one proof of a check: a builder given one does not check it again.
"""

import dataclasses

import numpy as np
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed
from pydrake.systems.analysis import SimulatorConfig

from afofc_drake.diagrams.actuation import ActuationConfig, DisturbanceConfig
from afofc_drake.diagrams.controllers import ControllerBuilder, ControllerConfig, Fuzzy, builder_of, validate_controller
from afofc_drake.diagrams.drivers import Direct, DriverConfig, validate_driver
from afofc_drake.diagrams.references import (
    ReferenceConfig,
    SquareWave,
    reference_period,
    reference_start,
    validate_reference,
)
from afofc_drake.diagrams.sensing import EncoderConfig
from afofc_drake.diagrams.torque_filter import TorqueFilterConfig
from afofc_drake.models.plant_config import PlantConfig, plant_num_joints, validate_plant
from afofc_drake.models.two_link import TwoLinkArm
from afofc_drake.scenario.configs import (
    PayloadConfig,
    SamplingConfig,
    SmoothnessConfig,
    default_simulator_config,
    validate_simulator,
)
from afofc_drake.systems.high_gain_observer import ObserverConfig
from afofc_drake.systems.joint_friction import FrictionConfig
from afofc_drake.validation import CheckContext, InputError, require_positive

FEEDBACK_KINDS = ("state", "output")


@dataclasses.dataclass
class Scenario:
    description: str = ""  # one line, shown by afofc list and on the run's report
    feedback: str = "output"  # "state" (Theorem 1: e measured) or "output" (Theorem 2: e from the observer)
    duration: float = 16.0  # [s]
    steady_start: float = 8.0  # [s] steady-state metrics over t >= steady_start (the last reference period)
    log_period: float = 0.01  # [s] logging period of every VectorLogSink
    # A run whose |q_d - q| passes this on any joint has lost the arm, whatever its end (every shipped preset stays
    # well inside it: the paper's own gains reach 2.2 rad). The comment on the field's line is the docs' field table's.
    lost_error: float = 3.0  # [rad] a tracking error past this on any joint: status "lost"
    # A joint with limits is lost sooner: an error past half its range means the arm fell to a limit or swung across
    # it (on a light arm's short joint range the error of an arm that fell may never reach lost_error).
    lost_range_share: float = 0.5  # [-] a joint with limits is also lost past this share of its range (0: off)
    # !TwoLinkArm {...} (the default type, so an untagged mapping is a TwoLinkArm) or !LibraryRobot {name: ur5}
    plant: PlantConfig = dataclasses.field(default_factory=TwoLinkArm)
    # !Fuzzy {...} (the default type), !Pd {...}, !ComputedTorque {...}, !SlotineLi {...} or !Python {...}:
    # the controller that runs, with its own settings only (diagrams.controllers)
    controller: ControllerConfig = dataclasses.field(default_factory=Fuzzy)
    # !SquareWave {...} (the default type, so an untagged mapping is a square wave), !Sines {...}, !Waypoints {...},
    # !JointTrajectory {file: ...} or !TaskSpace {...}: the task the arm tracks (diagrams.references)
    reference: ReferenceConfig = dataclasses.field(default_factory=SquareWave)
    # The high-gain observer of the output-feedback loop (read only under feedback: output). It belongs to the
    # loop, not to one controller: every controller of an output-feedback loop reads the same e_hat, v_hat.
    observer: ObserverConfig = dataclasses.field(default_factory=ObserverConfig)
    # An optional first-order low-pass on the controller's torque, before the actuation (off by default)
    torque_filter: TorqueFilterConfig = dataclasses.field(default_factory=TorqueFilterConfig)
    actuation: ActuationConfig = dataclasses.field(default_factory=ActuationConfig)
    sampling: SamplingConfig = dataclasses.field(default_factory=SamplingConfig)
    disturbance: DisturbanceConfig = dataclasses.field(default_factory=DisturbanceConfig)
    encoder: EncoderConfig = dataclasses.field(default_factory=EncoderConfig)
    friction: FrictionConfig = dataclasses.field(default_factory=FrictionConfig)
    payload: PayloadConfig = dataclasses.field(default_factory=PayloadConfig)
    smoothness: SmoothnessConfig = dataclasses.field(default_factory=SmoothnessConfig)
    simulator: SimulatorConfig = dataclasses.field(default_factory=default_simulator_config)
    # !Direct {} (the default type: no driver, the torque reaches the actuation unchanged), !Iiwa {...} or !Panda
    # {...}: the messages `afofc arm` and `afofc control` exchange, and the real driver's behaviours (gravity
    # compensation, rate limit, low-pass, lost commands, expiry, brake; diagrams.drivers), applied by the same
    # blocks in process (after the controller's torque) and in the arm. The default keeps every preset's numbers
    # those of the loop alone; `--set 'driver=!Panda {}'` puts a Franka's driver in any run, sweep or tune
    driver: DriverConfig = dataclasses.field(default_factory=Direct)

    @property
    def num_joints(self) -> int:
        return plant_num_joints(self.plant)

    @property
    def home(self) -> np.ndarray:
        """[rad] the home posture: the reference at t = 0 (the square wave's offset), where the plant starts at rest."""
        return reference_start(self.reference, self.plant)

    @property
    def reference_period(self) -> float:
        """[s] the reference's natural period (the studies' per-period checks): the square wave's period, the
        slowest sine's, or a task's duration (``diagrams.references.reference_period``)."""
        return reference_period(self.reference, self.plant)


@dataclasses.dataclass(eq=False)
class CheckedScenario(Scenario):
    """A ``Scenario`` that is checked: making one checks it (``check_scenario``, or ``dataclasses.replace`` of one,
    which checks the result), and it is not changed in place. A builder given one does not check it again. It
    holds the controller slot's builder that its check made (``slot_builder``: for ``!Python``, the one call of
    its factory).

    It travels to a study's worker as its YAML text and is read back there as a ``CheckedScenario`` without a
    second check: its type says it was checked where it was made (its slot builder is made again there, on first
    use)."""

    def __post_init__(self):
        _check(self)
        object.__setattr__(self, "_slot_builder", builder_of(self.controller))  # named now if a factory fails
        object.__setattr__(self, "_sealed", True)

    def __setattr__(self, name, value):
        if getattr(self, "_sealed", False):
            raise dataclasses.FrozenInstanceError(f"a CheckedScenario is not changed in place ({name}): use "
                                                  "dataclasses.replace, which checks the result")
        object.__setattr__(self, name, value)

    def __reduce__(self):
        return _checked_from_yaml, (yaml_dump_typed(plain(self)),)

    @property
    def slot_builder(self) -> ControllerBuilder:
        """The controller slot's builder of this scenario's controller (``diagrams.controllers.builder_of``)."""
        if getattr(self, "_slot_builder", None) is None:
            object.__setattr__(self, "_slot_builder", builder_of(self.controller))
        return self._slot_builder


def _checked_from_yaml(text: str) -> CheckedScenario:
    """A pickled ``CheckedScenario`` back: checked where it was made, so not again."""
    checked = object.__new__(CheckedScenario)
    checked.__dict__.update(vars(yaml_load_typed(schema=Scenario, data=text)), _sealed=True)
    return checked


def _fields(s: Scenario) -> dict:
    return {f.name: getattr(s, f.name) for f in dataclasses.fields(Scenario)}


def check_scenario(s: Scenario) -> CheckedScenario:
    """Check every field, each part by its own ``validate(context)``; raise InputError naming the first bad one.
    A ``CheckedScenario`` is returned as it is."""
    if isinstance(s, CheckedScenario):
        return s
    if not isinstance(s, Scenario):
        raise InputError(f"expected a Scenario, got {type(s).__name__}")
    return CheckedScenario(**_fields(s))


def plain(s: Scenario) -> Scenario:
    """A plain ``Scenario`` of ``s`` (the same parts), one that may be changed in place and is checked again."""
    return Scenario(**_fields(s)) if isinstance(s, CheckedScenario) else s


def _check(s: Scenario) -> None:
    validate_plant(s.plant, CheckContext(prefix="plant"))
    n = s.num_joints
    if s.feedback not in FEEDBACK_KINDS:
        raise InputError(f"feedback must be one of {FEEDBACK_KINDS}, got {s.feedback!r}")
    require_positive("duration", s.duration)
    if not (0 <= s.steady_start < s.duration):
        raise InputError(f"steady_start must be in [0, duration) = [0, {s.duration}), got {s.steady_start!r}")
    require_positive("log_period", s.log_period)
    require_positive("lost_error", s.lost_error)
    if not (0 <= s.lost_range_share <= 1):
        raise InputError(f"lost_range_share must be in [0, 1] (a share of each joint's range; 0: off), got "
                         f"{s.lost_range_share!r}")
    if s.log_period > s.duration - s.steady_start:
        raise InputError(f"log_period must be in (0, duration - steady_start] = (0, {s.duration - s.steady_start}] "
                         f"so that the steady window has samples, got {s.log_period!r}")
    context = CheckContext(num_joints=n, duration=s.duration, plant=s.plant)
    s.sampling.validate(context.at("sampling"))
    # The parts read the controller's tick from here on (the square wave's jumps fall on ticks).
    context = dataclasses.replace(context, sample_period=s.sampling.period)
    validate_reference(s.reference, context.at("reference"))
    validate_controller(s.controller, context.at("controller"))
    for name in ("observer", "actuation", "torque_filter", "disturbance", "encoder", "friction", "payload",
                 "smoothness"):
        getattr(s, name).validate(context.at(name))
    validate_driver(s.driver, context.at("driver"))
    if isinstance(s.controller, Fuzzy) and s.controller.fuzzy.warm_start and s.driver.gravity_compensation:
        raise InputError("controller.fuzzy.warm_start: true starts Theta at the torque that holds the arm, and the "
                         "driver adds g(q) itself (driver.gravity_compensation: true): gravity would count twice")
    validate_simulator(s.simulator, context.at("simulator"))


def likely_causes(s: Scenario) -> str:
    """The parameters that most often make a run of this loop diverge or stall, with their values."""
    hints = []
    if s.feedback == "output":
        hints.append(f"the observer's eps (observer.eps = {s.observer.eps:g} s: poles near 1/eps, peaking when large, "
                     "stiff when small)")
    if isinstance(s.controller, Fuzzy):
        c = s.controller
        hints.append(f"the adaptation gains (controller.fuzzy.gamma = {c.fuzzy.gamma:g}, controller.robust.gamma = "
                     f"{c.robust.gamma:g})")
    c = s.simulator
    if not c.use_error_control:
        hints.append(f"the fixed step (simulator.max_step_size = {c.max_step_size:g} s, no error control)")
    return "; ".join(hints) or "the scenario's gains"
