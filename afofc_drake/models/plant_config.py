"""The plant slot of a scenario: a ``TwoLinkArm`` in closed form, a named robot, or an arm from a URDF file.

No ``from __future__ import annotations`` here: pydrake's YAML reader needs real types in the
dataclass fields of a scenario.
"""

import dataclasses
import typing

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import BodyIndex

from afofc_drake.laws.home import least_coupled_home
from afofc_drake.laws.joint_scale import square_wave_peak_acceleration
from afofc_drake.models.keyed_cache import KeyedCache
from afofc_drake.models.robots import (
    KNOWN_ROBOTS,
    TWO_LINK_ROBOTS,
    Robot,
    effort_limits,
    load_robot,
    load_two_link_robot,
    load_urdf_arm,
    make_plant,
)
from afofc_drake.models.two_link import TwoLinkArm
from afofc_drake.models.urdf_arm import UrdfArm, prepare_urdf
from afofc_drake.validation import CheckContext, InputError


@dataclasses.dataclass
class LibraryRobot:
    """The plant slot's variant by name: any arm of ``KNOWN_ROBOTS`` (YAML: ``plant: !LibraryRobot {name: ur5}``)."""

    name: str = "paper-arm"  # one of KNOWN_ROBOTS

    def validate(self, context: CheckContext) -> None:
        if self.name not in KNOWN_ROBOTS:
            raise InputError(f"{context.field('name')}: unknown robot {self.name!r}; known robots: "
                             f"{', '.join(KNOWN_ROBOTS)}")


PlantConfig = typing.Union[TwoLinkArm, LibraryRobot, UrdfArm]  # noqa: UP007 (pydrake's YAML reads typing.Union)

PLANT_CONTEXT = CheckContext(prefix="plant")  # where a plant config handed in from Python names its bad field


# An arm's joint count and effort limits, and its home for a reference's range: read once per key in a process.
ARM_INFO = KeyedCache("arm_info")
HOMES = KeyedCache("homes")


def _urdf_arm_info(file: str, joints: tuple[str, ...]) -> tuple[int, tuple[float, ...]]:
    def read():
        prepared = prepare_urdf(file, joints)
        return len(prepared.arm_joints), tuple(prepared.effort_limits[name] for name in prepared.arm_joints)

    return ARM_INFO.get(repr(("UrdfArm", file, joints)), read)


def _library_robot_info(name: str) -> tuple[int, tuple[float, ...]]:
    def read():
        plant = load_robot(name).plant
        return plant.num_velocities(), tuple(effort_limits(plant))

    return ARM_INFO.get(repr(("LibraryRobot", name)), read)


@dataclasses.dataclass(frozen=True)
class PlantVariant:
    """What the plant slot does with one variant: its model in Drake (``plant``) and in both libraries
    (``robot``), its joint count and declared effort limits [N m] without a diagram (``info``), the key of its
    least-coupled home (None: the home is q = 0), and the closed-form arm behind it (None: none)."""

    plant: typing.Callable  # (config, time_step, approximation) -> MultibodyPlant
    robot: typing.Callable  # (config) -> Robot
    info: typing.Callable  # (config) -> (num_joints, effort limits)
    home_key: typing.Callable | None  # (config) -> a hashable key that _home_of rebuilds the config from
    two_link: typing.Callable  # (config) -> TwoLinkArm | None


PLANT_VARIANTS = {
    TwoLinkArm: PlantVariant(
        plant=lambda c, h, a: make_plant(c, h, a), robot=load_two_link_robot,
        # the generated URDF's 1e6 is a placeholder, not a limit
        info=lambda c: (c.num_joints, (np.inf,) * c.num_joints), home_key=None, two_link=lambda c: c),
    LibraryRobot: PlantVariant(
        plant=lambda c, h, a: load_robot(c.name, h, a).plant, robot=lambda c: load_robot(c.name),
        info=lambda c: _library_robot_info(c.name), home_key=lambda c: ("LibraryRobot", (c.name,)),
        two_link=lambda c: TWO_LINK_ROBOTS.get(c.name)),
    UrdfArm: PlantVariant(
        plant=lambda c, h, a: load_urdf_arm(c, h, a).plant, robot=load_urdf_arm,
        info=lambda c: _urdf_arm_info(c.file, tuple(c.joints)),
        home_key=lambda c: ("UrdfArm", (c.file, tuple(c.joints), c.gravity)), two_link=lambda c: None),
}


def validate_plant(config: PlantConfig, context: CheckContext = PLANT_CONTEXT) -> None:
    """The slot's check: one of its variants, then the variant's own ``validate(context)``."""
    if type(config) not in PLANT_VARIANTS:
        raise InputError(f"{context.prefix} must be a !TwoLinkArm, a !LibraryRobot or a !UrdfArm, got "
                         f"{type(config).__name__}")
    config.validate(context)


def _variant(config: PlantConfig) -> PlantVariant:
    """The table's entry of a checked ``config`` (the check again for one handed in from Python)."""
    validate_plant(config)
    return PLANT_VARIANTS[type(config)]


def make_loop_plant(config: PlantConfig, time_step: float = 0.0, approximation: str = "lagged") -> MultibodyPlant:
    """The finalized plant of a scenario's plant slot: a ``TwoLinkArm``, a named robot or a ``UrdfArm``;
    continuous when ``time_step`` = 0, else discrete with ``approximation`` (``robots.DISCRETE_APPROXIMATIONS``)."""
    return _variant(config).plant(config, time_step, approximation)


def plant_num_joints(config: PlantConfig) -> int:
    """Joint count of a plant slot occupant, without building a diagram (read once per arm: ``ARM_INFO``)."""
    return _variant(config).info(config)[0]


def plant_effort_limits(config: PlantConfig) -> np.ndarray:
    """Per-joint effort limits [N m] that the model file declares (inf where it declares none)."""
    return np.array(_variant(config).info(config)[1], dtype=float)


def two_link_arm_of(config: PlantConfig) -> TwoLinkArm | None:
    """The closed-form arm behind a plant slot occupant (a TwoLinkArm or a named paper arm), else None."""
    return _variant(config).two_link(config)


def scaled_mass_context(plant: MultibodyPlant, scale: float):
    """A context of ``plant`` whose every body's mass (hence its rotational inertia) is x ``scale``.

    Drake stores a body's spatial inertia as its mass times a unit inertia, so SetMass scales both.
    """
    context = plant.CreateDefaultContext()
    for index in range(1, plant.num_bodies()):  # body 0 is the world
        body = plant.get_body(BodyIndex(index))
        body.SetMass(context, body.get_mass(context) * scale)
    return context


def _home_of(kind: str, key: tuple, amplitude: tuple[float, ...], acceleration: tuple[float, ...]) -> tuple[float, ...]:
    return HOMES.get(repr((kind, key, amplitude, acceleration)), lambda: _least_coupled(kind, key, amplitude,
                                                                                        acceleration))


def _least_coupled(kind: str, key: tuple, amplitude: tuple[float, ...], acceleration: tuple[float, ...]):
    config = LibraryRobot(*key) if kind == "LibraryRobot" else UrdfArm(key[0], list(key[1]), key[2])
    plant = make_loop_plant(config)
    context = plant.CreateDefaultContext()

    def mass_matrix(q):
        plant.SetPositions(context, q)
        return plant.CalcMassMatrix(context)

    def gravity(q):
        plant.SetPositions(context, q)
        return -plant.CalcGravityGeneralizedForces(context)

    limits = effort_limits(plant)
    effort = np.where(np.isfinite(limits), limits, 1e3)  # [N m] a joint with no limit: its gravity barely counts
    home = least_coupled_home(mass_matrix, gravity, plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits(),
                              np.asarray(amplitude), np.asarray(acceleration), effort)
    return tuple(float(round(v, 3)) for v in home)


def plant_home(config: PlantConfig, amplitude, wn: float | None = None, peak_acceleration=None) -> np.ndarray:
    """[rad] the arm's own home posture for a reference of ``amplitude`` [rad] per joint about it, whose peak
    acceleration is ``peak_acceleration`` [rad/s^2] per joint, or a filtered square wave's of natural frequency
    ``wn`` [rad/s]: zero for a ``TwoLinkArm``; else the least-coupled posture (``laws.home.least_coupled_home``),
    rounded to 1 mrad."""
    variant = _variant(config)
    if variant.home_key is None:
        return np.zeros(plant_num_joints(config))
    if peak_acceleration is None:
        peak_acceleration = square_wave_peak_acceleration(amplitude, wn)
    amplitude = tuple(float(a) for a in amplitude)
    acceleration = tuple(float(a) for a in peak_acceleration)
    return np.array(_home_of(*variant.home_key(config), amplitude, acceleration))


def load_plant_robot(config: PlantConfig) -> Robot:
    """The plant slot occupant in both libraries (Drake's plant and Pinocchio's model, with their joint map)."""
    return _variant(config).robot(config)
