"""Scenarios: every number a run depends on, in one typed tree loaded from YAML.

Loaded with ``pydrake.common.yaml.yaml_load_typed``; the presets live in
``afofc_drake/scenario/presets/*.yaml``, and a user's own YAML file works the same way (fields it leaves
out keep the defaults below, which are the paper's Section V values). ``validate_scenario``
checks every field, naming it, before any diagram is built or simulation started.
"""

import dataclasses
import typing

import numpy as np
from pydrake.systems.analysis import SimulatorConfig

from afofc_drake.laws.adaptation import lyapunov_P
from afofc_drake.laws.fuzzy import check_rule_base
from afofc_drake.models.plant_config import PlantConfig, plant_effort_limits, plant_num_joints
from afofc_drake.models.two_link import TwoLinkArm
from afofc_drake.scenario.configs import (
    ActuationConfig,
    ComputedTorqueConfig,
    DisturbanceConfig,
    EncoderConfig,
    FrictionConfig,
    FuzzyConfig,
    GainsConfig,
    JointScaleConfig,
    ObserverConfig,
    PayloadConfig,
    ReferenceConfig,
    RobustConfig,
    SamplingConfig,
    SlotineLiConfig,
    default_simulator_config,
)
from afofc_drake.validation import (
    InputError,
    require_divides,
    require_finite,
    require_nonnegative,
    require_positive,
)

FEEDBACK_KINDS = ("state", "output")
DISTURBANCE_KINDS = ("none", "constant", "sinusoid")
JOINT_SCALE_SOURCES = ("none", "home_inertia", "per_unit_inertia", "listed")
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
    controller: str = "fuzzy"  # the controller slot's occupant: a key of diagrams.controllers.CONTROLLERS
    reference: ReferenceConfig = dataclasses.field(default_factory=ReferenceConfig)
    gains: GainsConfig = dataclasses.field(default_factory=GainsConfig)
    fuzzy: FuzzyConfig = dataclasses.field(default_factory=FuzzyConfig)
    robust: RobustConfig = dataclasses.field(default_factory=RobustConfig)
    observer: ObserverConfig = dataclasses.field(default_factory=ObserverConfig)
    joint_scale: JointScaleConfig = dataclasses.field(default_factory=JointScaleConfig)
    actuation: ActuationConfig = dataclasses.field(default_factory=ActuationConfig)
    sampling: SamplingConfig = dataclasses.field(default_factory=SamplingConfig)
    computed_torque: ComputedTorqueConfig = dataclasses.field(default_factory=ComputedTorqueConfig)
    slotine_li: SlotineLiConfig = dataclasses.field(default_factory=SlotineLiConfig)
    disturbance: DisturbanceConfig = dataclasses.field(default_factory=DisturbanceConfig)
    encoder: EncoderConfig = dataclasses.field(default_factory=EncoderConfig)
    friction: FrictionConfig = dataclasses.field(default_factory=FrictionConfig)
    payload: PayloadConfig = dataclasses.field(default_factory=PayloadConfig)
    simulator: SimulatorConfig = dataclasses.field(default_factory=default_simulator_config)

    @property
    def num_joints(self) -> int:
        return plant_num_joints(self.plant)

    @property
    def home(self) -> np.ndarray:
        """[rad] the home posture: the reference's offset, where the plant and the reference start at rest."""
        return np.asarray(self.reference.offset, dtype=float)


def _require_len(name: str, value, size: int) -> None:
    if len(value) != size:
        raise InputError(f"{name} must have {size} entries (one per joint), got {len(value)}")


def _check_listed(name: str, config, sources: tuple[str, ...], field: str, n: int) -> None:
    source = getattr(config, field)
    if source not in sources:
        raise InputError(f"{name}.{field} must be one of {sources}, got {source!r}")
    if source == "listed":
        _require_len(f"{name}.values", config.values, n)
        require_positive(f"{name}.values", config.values)
    elif config.values:
        raise InputError(f"{name}.values is only read with {field}: listed, got {config.values!r} with {source!r}")


def validate_scenario(s: Scenario) -> Scenario:
    """Check every field; raise InputError naming the first bad one. Returns ``s``."""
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
    s.reference.validate(n)
    _require_len("gains.KP", s.gains.KP, n)
    _require_len("gains.KD", s.gains.KD, n)
    _require_len("gains.Q", s.gains.Q, 2 * n)
    require_positive("gains.KP", s.gains.KP)
    require_positive("gains.KD", s.gains.KD)
    require_positive("gains.Q", s.gains.Q)
    require_positive("gains.phi_g0", s.gains.phi_g0)
    lyapunov_P(np.diag(s.gains.KP), np.diag(s.gains.KD), np.diag(s.gains.Q))
    s.fuzzy.validate()
    check_rule_base(s.fuzzy.rule_base, n)
    s.robust.validate()
    s.observer.validate(n)
    _check_listed("joint_scale", s.joint_scale, JOINT_SCALE_SOURCES, "source", n)
    require_positive("joint_scale.reference_inertia", s.joint_scale.reference_inertia)
    require_nonnegative("joint_scale.load_margin", s.joint_scale.load_margin)
    _check_listed("actuation", s.actuation, ACTUATOR_LIMIT_SOURCES, "limit", n)
    if s.actuation.limit == "urdf" and not np.all(np.isfinite(plant_effort_limits(s.plant))):
        raise InputError(f"actuation.limit: urdf, but the model file of {s.plant} declares no effort limit on "
                         "some joints; use limit: listed with values")
    require_nonnegative("sampling.period", s.sampling.period)
    if s.sampling.period > s.duration:
        raise InputError(f"sampling.period must be in [0, duration] = [0, {s.duration}], got {s.sampling.period!r}")
    if s.sampling.period > 0:
        require_divides("sampling.period", s.sampling.period, s.reference.period / 2, "reference.period / 2")
    d = s.disturbance
    if d.kind not in DISTURBANCE_KINDS:
        raise InputError(f"disturbance.kind must be one of {DISTURBANCE_KINDS}, got {d.kind!r}")
    if d.kind != "none":  # with no disturbance its amplitude is not read
        _require_len("disturbance.amplitude", d.amplitude, n)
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
            _require_len(f"friction.{name}", getattr(f, name), n)
            require_nonnegative(f"friction.{name}", getattr(f, name))
    require_positive("friction.velocity_scale", f.velocity_scale)
    require_nonnegative("payload.mass", s.payload.mass)
    if s.payload.mass > 0 and not (0 < s.payload.at_time < s.duration):
        raise InputError(f"payload.at_time must be in (0, duration) = (0, {s.duration}), got {s.payload.at_time!r}")
    if len(s.payload.offset) != 3:
        raise InputError(f"payload.offset must have 3 entries (x, y, z in the last link's frame), got "
                         f"{len(s.payload.offset)}")
    require_finite("payload.offset", s.payload.offset)
    c = s.simulator
    if c.integration_scheme not in INTEGRATION_SCHEMES:
        raise InputError(f"simulator.integration_scheme must be one of {INTEGRATION_SCHEMES}, got {c.integration_scheme!r}")
    require_positive("simulator.max_step_size", c.max_step_size)
    require_positive("simulator.accuracy", c.accuracy)
    if c.accuracy > 1:
        raise InputError(f"simulator.accuracy must be in (0, 1], got {c.accuracy!r}")
    return s


def likely_causes(s: Scenario) -> str:
    """The parameters that most often make a run of this loop diverge or stall, with their values."""
    hints = []
    if s.feedback == "output":
        hints.append(f"the observer's eps (observer.eps = {s.observer.eps:g} s: poles near 1/eps, peaking when large, "
                     "stiff when small)")
    if s.controller == "fuzzy":
        hints.append(f"the adaptation gains (fuzzy.gamma = {s.fuzzy.gamma:g}, robust.gamma = {s.robust.gamma:g})")
    c = s.simulator
    if not c.use_error_control:
        hints.append(f"the fixed step (simulator.max_step_size = {c.max_step_size:g} s, no error control)")
    return "; ".join(hints) or "the scenario's gains"
