"""Scenarios: every number a run depends on, in one typed tree loaded from YAML.

Loaded with ``pydrake.common.yaml.yaml_load_typed``; the presets live in
``afofc_drake/presets/*.yaml``, and a user's own YAML file works the same way (fields it leaves
out keep the defaults below, which are the paper's Section V values). ``validate_scenario``
checks every field, naming it, before any diagram is built or simulation started.
"""

import dataclasses
import typing
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed, yaml_load, yaml_load_typed
from pydrake.systems.analysis import SimulatorConfig

from afofc_drake.adaptation import lyapunov_P
from afofc_drake.fuzzy import check_rule_base
from afofc_drake.models.plant_config import PlantConfig, plant_effort_limits, plant_num_joints, two_link_arm_of
from afofc_drake.models.two_link import TwoLinkArm
from afofc_drake.systems.adaptive_fuzzy_controller import FuzzyAdaptationParams
from afofc_drake.systems.high_gain_observer import ObserverParams
from afofc_drake.systems.robust_adaptive_term import RobustTermParams
from afofc_drake.systems.square_wave_reference import ReferenceParams
from afofc_drake.validation import (
    InputError,
    require_divides,
    require_finite,
    require_nonnegative,
    require_positive,
)

PRESET_DIR = Path(__file__).parent / "presets"
FEEDBACK_KINDS = ("state", "output")
DISTURBANCE_KINDS = ("none", "constant", "sinusoid")
# Occupants of the controller slot (each built by its own function in afofc_drake/diagrams/).
CONTROLLER_KINDS = ("fuzzy", "computed-torque", "pd", "slotine-li")
JOINT_SCALE_SOURCES = ("none", "home_inertia", "listed")
ACTUATOR_LIMIT_SOURCES = ("none", "urdf", "listed")
INTEGRATION_SCHEMES = ("runge_kutta2", "runge_kutta3", "runge_kutta5", "bogacki_shampine3",
                       "radau1", "radau3", "implicit_euler", "explicit_euler", "semi_explicit_euler",
                       "velocity_implicit_euler")


@dataclasses.dataclass
class GainsConfig:
    KP: list[float] = dataclasses.field(default_factory=lambda: [150.0, 150.0])  # [1/s^2] diagonal of KP
    KD: list[float] = dataclasses.field(default_factory=lambda: [120.0, 120.0])  # [1/s] diagonal of KD
    Q: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0, 1.0, 1.0])  # [-] diagonal of Q (2n)
    phi_g0: float = 1.0  # [1/(kg m^2)] known bound standing in for M^-1 (Assumption 2); 1 = model-free


@dataclasses.dataclass
class DisturbanceConfig:
    kind: str = "none"  # "none", "constant" or "sinusoid": d in M q'' + C q' + G = tau + d
    amplitude: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])  # [N m] per joint
    frequency: float = 1.0  # [rad/s] sinusoid only
    phase: float = 0.0  # [rad] sinusoid only


@dataclasses.dataclass
class EncoderConfig:
    counts_per_rev: int = 0  # [counts/rev] quantisation of the measured q; 0 = none
    noise_std: float = 0.0  # [rad] standard deviation of additive Gaussian noise; 0 = none
    seed: int = 0  # noise seed
    sample_period: float = 0.001  # [s] encoder sampling when quantisation or noise is on

    @property
    def ideal(self) -> bool:
        return self.counts_per_rev == 0 and self.noise_std == 0.0


@dataclasses.dataclass
class JointScaleConfig:
    """Per-joint scale k_j of the fuzzy controller's torque: tau = diag(k) clip(tau_d + tau_s, -S, S).

    Equivalent to scaling joint j's adaptation gains Gd, Gs, its boxes and its budget S by k_j (the
    laws are linear in Theta, so Theta_j = k_j Theta~_j). It is model knowledge taken from the URDF:
    ``home_inertia`` uses k_j = M_jj(q_home) / max_i M_ii(q_home), in (0, 1]; ``listed`` takes
    ``values``. In the Lyapunov argument the plant's input matrix becomes M^-1 diag(k), and phi_g0
    bounds that instead of M^-1 (Assumption 2): with k from the home inertia, M^-1 diag(k) is close
    to I / max M_ii near home, which is what the scalar phi_g0 assumes.
    """

    source: str = "none"  # "none" (k = 1), "home_inertia" or "listed"
    values: list[float] = dataclasses.field(default_factory=list)  # [-] k_j per joint, for "listed"


@dataclasses.dataclass
class ActuationConfig:
    """An actuator limit between the controller and the plant (the controller's own bound S is separate)."""

    limit: str = "none"  # "none", "urdf" (the model file's effort limits) or "listed"
    values: list[float] = dataclasses.field(default_factory=list)  # [N m] per joint, for "listed"


@dataclasses.dataclass
class ComputedTorqueConfig:
    """The computed-torque baseline (eq. 4) on Drake's InverseDynamicsController; gains are gains.KP, KD."""

    model_mass_scale: float = 1.0  # [-] the controller's model: every link's mass (and inertia) x this; 1 = exact


@dataclasses.dataclass
class SlotineLiConfig:
    """The Slotine-Li adaptive baseline (two-link arms): tau = Y p_hat + K s, s = e2 + Lambda e1."""

    Lambda: list[float] = dataclasses.field(default_factory=lambda: [10.0, 10.0])  # [1/s] per joint
    K: list[float] = dataclasses.field(default_factory=lambda: [400.0, 400.0])  # [N m s/rad] per joint
    gamma: list[float] = dataclasses.field(default_factory=lambda: [50.0, 50.0])  # [kg^2 s/(N m rad)] for (m1, m2)
    model_mass_scale: float = 1.0  # [-] initial estimates p_hat(0) = the plant's (m1, m2) x this


@dataclasses.dataclass
class SamplingConfig:
    """The controller as a sampled-data system: every ``period`` the encoder samples q (under state
    feedback q' too), the reference, the observer (both exact ZOH steps), Theta and theta_s take one
    discrete step, and the torque is held until the next tick. The plant stays continuous."""

    period: float = 0.0  # [s] 0 = the continuous controller


def default_simulator_config() -> SimulatorConfig:
    return SimulatorConfig(integration_scheme="runge_kutta3", max_step_size=0.01, accuracy=1e-4)


@dataclasses.dataclass
class Scenario:
    description: str = ""
    feedback: str = "output"  # "state" (Theorem 1: e measured) or "output" (Theorem 2: e from the observer)
    duration: float = 16.0  # [s]
    steady_start: float = 8.0  # [s] steady-state metrics over t >= steady_start (the last reference period)
    log_period: float = 0.01  # [s] logging period of every VectorLogSink
    # !TwoLinkArm {...} (the default type, so an untagged mapping is a TwoLinkArm) or !LibraryRobot {name: ur5}
    plant: PlantConfig = dataclasses.field(default_factory=TwoLinkArm)
    controller: str = "fuzzy"  # the controller slot's occupant, one of CONTROLLER_KINDS
    reference: ReferenceParams = dataclasses.field(default_factory=ReferenceParams)
    gains: GainsConfig = dataclasses.field(default_factory=GainsConfig)
    fuzzy: FuzzyAdaptationParams = dataclasses.field(default_factory=FuzzyAdaptationParams)
    robust: RobustTermParams = dataclasses.field(default_factory=RobustTermParams)
    observer: ObserverParams = dataclasses.field(default_factory=ObserverParams)
    joint_scale: JointScaleConfig = dataclasses.field(default_factory=JointScaleConfig)
    actuation: ActuationConfig = dataclasses.field(default_factory=ActuationConfig)
    sampling: SamplingConfig = dataclasses.field(default_factory=SamplingConfig)
    computed_torque: ComputedTorqueConfig = dataclasses.field(default_factory=ComputedTorqueConfig)
    slotine_li: SlotineLiConfig = dataclasses.field(default_factory=SlotineLiConfig)
    disturbance: DisturbanceConfig = dataclasses.field(default_factory=DisturbanceConfig)
    encoder: EncoderConfig = dataclasses.field(default_factory=EncoderConfig)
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
        raise InputError(f"plant must be a !TwoLinkArm or a !LibraryRobot, got {type(s.plant).__name__}")
    s.plant.validate("plant")
    n = s.num_joints
    if s.controller not in CONTROLLER_KINDS:
        raise InputError(f"controller must be one of {CONTROLLER_KINDS}, got {s.controller!r}")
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
    _check_listed("actuation", s.actuation, ACTUATOR_LIMIT_SOURCES, "limit", n)
    if s.actuation.limit == "urdf" and not np.all(np.isfinite(plant_effort_limits(s.plant))):
        raise InputError(f"actuation.limit: urdf, but the model file of {s.plant} declares no effort limit on "
                         "some joints; use limit: listed with values")
    require_positive("computed_torque.model_mass_scale", s.computed_torque.model_mass_scale)
    require_nonnegative("sampling.period", s.sampling.period)
    if s.sampling.period > s.duration:
        raise InputError(f"sampling.period must be in [0, duration] = [0, {s.duration}], got {s.sampling.period!r}")
    if s.sampling.period > 0:
        require_divides("sampling.period", s.sampling.period, s.reference.period / 2, "reference.period / 2")
    if s.controller == "slotine-li":
        if two_link_arm_of(s.plant) is None:
            raise InputError(f"controller: slotine-li needs a two-link arm (its regressor is the TwoLinkArm's), "
                             f"got plant {s.plant}")
        for name in ("Lambda", "K", "gamma"):
            _require_len(f"slotine_li.{name}", getattr(s.slotine_li, name), n)
            require_positive(f"slotine_li.{name}", getattr(s.slotine_li, name))
        require_positive("slotine_li.model_mass_scale", s.slotine_li.model_mass_scale)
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


def preset_names() -> list[str]:
    return sorted(p.stem for p in PRESET_DIR.glob("*.yaml"))


def _load(**kwargs) -> Scenario:
    try:
        return yaml_load_typed(**kwargs)
    except (RuntimeError, ValueError, TypeError) as err:
        raw = _raw_yaml(kwargs.get("data"), kwargs.get("filename"))
        raise InputError(_list_field_given_a_scalar(raw, kwargs["schema"]) or f"scenario: {err}") from err


def _raw_yaml(data: str | None, filename: str | None):
    try:
        return yaml_load(data=data) if data is not None else yaml_load(filename=filename)
    except Exception:  # noqa: BLE001 (only to improve a message; the typed loader's error stands)
        return None


def _list_field_given_a_scalar(raw, schema, prefix: str = "") -> str | None:
    """The message for a list field (per joint, or Q's 2n entries) given a single value (``yaml_load_typed`` says
    "'float' object is not iterable"), found by walking the untyped YAML along the dataclasses."""
    if not isinstance(raw, dict) or not dataclasses.is_dataclass(schema):
        return None
    hints = typing.get_type_hints(schema)
    for key, value in raw.items():
        hint = hints.get(key)
        if hint is None:
            continue
        if typing.get_origin(hint) is list and not isinstance(value, list):
            return f"{prefix}{key} must be a list (e.g. [{value}, {value}]), got the single value {value!r}"
        found = _list_field_given_a_scalar(value, hint, f"{prefix}{key}.")
        if found:
            return found
    return None


def load_scenario(name_or_path: str, overrides: list[str] = ()) -> Scenario:
    """A preset name (see ``preset_names()``) or a YAML file path, then ``key.sub=value`` overrides."""
    path = Path(name_or_path)
    if name_or_path in preset_names():
        path = PRESET_DIR / f"{name_or_path}.yaml"
    elif not path.is_file():
        raise InputError(f"unknown scenario {name_or_path!r}: not a preset ({', '.join(preset_names())}) "
                         "nor a YAML file")
    scenario = _load(schema=Scenario, filename=str(path))
    scenario = apply_overrides(scenario, overrides)
    return validate_scenario(scenario)


def apply_overrides(scenario: Scenario, overrides: list[str]) -> Scenario:
    """Apply ``a.b.c=value`` strings (value in YAML syntax, e.g. ``gains.KP=[200, 200]``)."""
    for item in overrides:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise InputError(f"override {item!r} must look like field.subfield=value")
        parts = key.strip().split(".")
        tags = _variant_tags(scenario, parts)
        text = value.strip()
        for part, tag in zip(reversed(parts), reversed(tags)):
            text = f"{{{part}: {tag}{text}}}"
        try:
            scenario = yaml_load_typed(data=text, defaults=scenario)
        except (RuntimeError, ValueError, TypeError) as err:
            hint = _list_field_given_a_scalar(_raw_yaml(text, None), Scenario)
            raise InputError(f"override {key.strip()!r}: {hint or err}") from err
    return scenario


def _variant_tags(scenario: Scenario, parts: list[str]) -> list[str]:
    """Per level of ``parts``, the YAML tag of the current variant where the field is a Union.

    For ``plant.name=ur10`` under ``plant: !LibraryRobot`` the ``plant`` level gets ``!LibraryRobot``, so the
    override edits the current variant instead of the untagged (first) type. The last level's value is
    the user's own YAML, which may carry its own tag.
    """
    tags, node = [], scenario
    for i, part in enumerate(parts):
        parent = node
        node = getattr(parent, part, None) if dataclasses.is_dataclass(parent) else None
        hint = typing.get_type_hints(type(parent)).get(part) if dataclasses.is_dataclass(parent) else None
        is_union = typing.get_origin(hint) is typing.Union
        tags.append(f"!{type(node).__name__} " if is_union and i < len(parts) - 1 and node is not None else "")
    return tags


def scenario_from_yaml_text(text: str) -> Scenario:
    return validate_scenario(_load(schema=Scenario, data=text))


def dump_scenario(scenario: Scenario) -> str:
    return yaml_dump_typed(scenario)
