"""Scenarios: every number a run depends on, in one typed tree loaded from YAML.

Loaded with ``pydrake.common.yaml.yaml_load_typed``; the presets live in
``afofc_drake/scenario/presets/*.yaml``, and a user's own YAML file works the same way (fields it leaves
out keep the defaults below, which are the paper's Section V values). ``validate_scenario``
checks every field, naming it, before any diagram is built or simulation started.
"""

import dataclasses
import hashlib
import typing

import numpy as np
from pydrake.common.yaml import yaml_dump_typed
from pydrake.systems.analysis import SimulatorConfig

from afofc_drake.diagrams.actuation import ActuationConfig, DisturbanceConfig
from afofc_drake.diagrams.controllers import ControllerConfig, Fuzzy
from afofc_drake.diagrams.drivers import DriverConfig, Iiwa
from afofc_drake.diagrams.references import (
    ReferenceConfig,
    SquareWave,
    reference_period,
    reference_start,
    validate_reference,
)
from afofc_drake.diagrams.sensing import EncoderConfig
from afofc_drake.diagrams.torque_filter import TorqueFilterConfig
from afofc_drake.models.plant_config import PlantConfig, plant_effort_limits, plant_num_joints
from afofc_drake.models.robots import DISCRETE_APPROXIMATIONS
from afofc_drake.models.two_link import TwoLinkArm
from afofc_drake.scenario.configs import PayloadConfig, SamplingConfig, SmoothnessConfig, default_simulator_config
from afofc_drake.systems.high_gain_observer import ObserverConfig
from afofc_drake.systems.joint_friction import FrictionConfig
from afofc_drake.validation import (
    InputError,
    require_finite,
    require_nonnegative,
    require_per_joint,
    require_positive,
)

FEEDBACK_KINDS = ("state", "output")
PLANT_CLOCKS = ("continuous", "discrete")
DISTURBANCE_KINDS = ("none", "constant", "sinusoid")
ACTUATOR_LIMIT_SOURCES = ("none", "urdf", "declared", "listed")
INTEGRATION_SCHEMES = ("runge_kutta2", "runge_kutta3", "runge_kutta5", "bogacki_shampine3",
                       "radau1", "radau3", "implicit_euler", "explicit_euler", "semi_explicit_euler",
                       "velocity_implicit_euler")


@dataclasses.dataclass
class Scenario:
    description: str = ""
    feedback: str = "output"  # "state" (Theorem 1: e measured) or "output" (Theorem 2: e from the observer)
    duration: float = 16.0  # [s]
    steady_start: float = 8.0  # [s] steady-state metrics over t >= steady_start (the last reference period)
    log_period: float = 0.01  # [s] logging period of every VectorLogSink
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
    # !Iiwa {...} (the default type) or !Panda {...}: the messages `afofc arm` and `afofc control` exchange, and
    # what the simulated arm's driver adds (diagrams.drivers); the in-process loop does not read it
    driver: DriverConfig = dataclasses.field(default_factory=Iiwa)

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


# The YAML text of every scenario checked in this process (bounded): a scenario is checked once on its way in
# (loading, or building a loop from Python), and a second check of the same text returns at once.
_CHECKED: dict[str, None] = {}
_CHECKED_LIMIT = 4096


def _fingerprint(s: Scenario) -> str:
    return hashlib.sha256(yaml_dump_typed(s).encode()).hexdigest()


def trust_scenario(s: Scenario, fingerprint: str | None = None) -> Scenario:
    """Mark ``s`` as checked, without checking it: a scenario read back from a result folder or handed to a worker
    by a study that checked it already. Returns ``s``."""
    if len(_CHECKED) >= _CHECKED_LIMIT:
        _CHECKED.pop(next(iter(_CHECKED)))
    _CHECKED[fingerprint or _fingerprint(s)] = None
    return s


def validate_scenario(s: Scenario) -> Scenario:
    """Check every field, the controller's included; raise InputError naming the first bad one. Returns ``s``.

    A scenario whose YAML text was checked (or trusted) before in this process is not checked again."""
    if not isinstance(s, Scenario):
        raise InputError(f"expected a Scenario, got {type(s).__name__}")
    fingerprint = _fingerprint(s)
    if fingerprint in _CHECKED:
        return s
    _check(s)
    return trust_scenario(s, fingerprint)


def _check(s: Scenario) -> None:
    if not isinstance(s.plant, typing.get_args(PlantConfig)):
        raise InputError(f"plant must be a !TwoLinkArm, a !LibraryRobot or a !UrdfArm, got {type(s.plant).__name__}")
    s.plant.validate("plant")
    n = s.num_joints
    if s.feedback not in FEEDBACK_KINDS:
        raise InputError(f"feedback must be one of {FEEDBACK_KINDS}, got {s.feedback!r}")
    require_positive("duration", s.duration)
    if not (0 <= s.steady_start < s.duration):
        raise InputError(f"steady_start must be in [0, duration) = [0, {s.duration}), got {s.steady_start!r}")
    require_positive("log_period", s.log_period)
    if s.log_period > s.duration - s.steady_start:
        raise InputError(f"log_period must be in (0, duration - steady_start] = (0, {s.duration - s.steady_start}] "
                         f"so that the steady window has samples, got {s.log_period!r}")
    validate_reference(s.reference, n, s.plant)
    if not isinstance(s.controller, typing.get_args(ControllerConfig)):
        raise InputError(f"controller must be a !Fuzzy, !Pd, !ComputedTorque, !SlotineLi or !Python, got "
                         f"{type(s.controller).__name__}")
    s.controller.validate(n, "controller")
    s.observer.validate(n)
    a = s.actuation
    if a.limit not in ACTUATOR_LIMIT_SOURCES:
        raise InputError(f"actuation.limit must be one of {ACTUATOR_LIMIT_SOURCES}, got {a.limit!r}")
    if a.limit == "listed":
        require_per_joint("actuation.values", a.values, n)
        require_positive("actuation.values", a.values)
    elif a.values:
        raise InputError(f"actuation.values is only read with limit: listed, got {a.values!r} with {a.limit!r}")
    if s.actuation.limit == "urdf" and not np.all(np.isfinite(plant_effort_limits(s.plant))):
        raise InputError(f"actuation.limit: urdf, but the model file of {s.plant} declares no effort limit on "
                         "some joints; use limit: listed with values")
    s.torque_filter.validate()
    require_nonnegative("sampling.period", s.sampling.period)
    if s.sampling.period > s.duration:
        raise InputError(f"sampling.period must be in [0, duration] = [0, {s.duration}], got {s.sampling.period!r}")
    if s.sampling.period > 0 and isinstance(s.reference, SquareWave):
        s.reference.check_sampling(s.sampling.period)
    if s.sampling.plant not in PLANT_CLOCKS:
        raise InputError(f"sampling.plant must be one of {PLANT_CLOCKS}, got {s.sampling.plant!r}")
    if s.sampling.plant == "discrete" and s.sampling.period == 0:
        raise InputError("sampling.plant: discrete steps the plant on the controller's clock, so it needs "
                         "sampling.period > 0 (e.g. 0.001)")
    if s.sampling.discrete_approximation not in DISCRETE_APPROXIMATIONS:
        raise InputError(f"sampling.discrete_approximation must be one of {tuple(DISCRETE_APPROXIMATIONS)} (they "
                         f"treat joint damping implicitly), got {s.sampling.discrete_approximation!r}")
    d = s.disturbance
    if d.kind not in DISTURBANCE_KINDS:
        raise InputError(f"disturbance.kind must be one of {DISTURBANCE_KINDS}, got {d.kind!r}")
    if d.kind != "none":  # with no disturbance its amplitude is not read
        require_per_joint("disturbance.amplitude", d.amplitude, n)
    require_finite("disturbance.amplitude", d.amplitude)
    require_nonnegative("disturbance.frequency", d.frequency)
    require_finite("disturbance.phase", d.phase)
    e = s.encoder
    if not (isinstance(e.counts_per_rev, int) and e.counts_per_rev >= 0):
        raise InputError(f"encoder.counts_per_rev must be an integer >= 0 (0 = no quantisation), got {e.counts_per_rev!r}")
    require_nonnegative("encoder.noise_std", e.noise_std)
    require_positive("encoder.sample_period", e.sample_period)
    if not (isinstance(e.delay_samples, int) and e.delay_samples >= 0):
        raise InputError(f"encoder.delay_samples must be an integer >= 0, got {e.delay_samples!r}")
    f = s.friction
    for name in ("viscous", "coulomb"):
        if getattr(f, name):
            require_per_joint(f"friction.{name}", getattr(f, name), n)
            require_nonnegative(f"friction.{name}", getattr(f, name))
    require_positive("friction.velocity_scale", f.velocity_scale)
    require_nonnegative("payload.mass", s.payload.mass)
    if s.payload.mass > 0 and not (0 < s.payload.at_time < s.duration):
        raise InputError(f"payload.at_time must be in (0, duration) = (0, {s.duration}), got {s.payload.at_time!r}")
    if len(s.payload.offset) != 3:
        raise InputError(f"payload.offset must have 3 entries (x, y, z in the last link's frame), got "
                         f"{len(s.payload.offset)}")
    require_finite("payload.offset", s.payload.offset)
    if not isinstance(s.driver, typing.get_args(DriverConfig)):
        raise InputError(f"driver must be an !Iiwa or a !Panda, got {type(s.driver).__name__}")
    s.driver.validate(n, "driver")
    require_positive("smoothness.cutoff", s.smoothness.cutoff)
    if not (0 <= s.smoothness.warn_share <= 1):
        raise InputError(f"smoothness.warn_share must be in [0, 1], got {s.smoothness.warn_share!r}")
    c = s.simulator
    if c.integration_scheme not in INTEGRATION_SCHEMES:
        raise InputError(f"simulator.integration_scheme must be one of {INTEGRATION_SCHEMES}, got {c.integration_scheme!r}")
    require_positive("simulator.max_step_size", c.max_step_size)
    require_positive("simulator.accuracy", c.accuracy)
    if c.accuracy > 1:
        raise InputError(f"simulator.accuracy must be in (0, 1], got {c.accuracy!r}")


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
