"""Load arms into Drake and Pinocchio: the paper's arm and arms from example-robot-data 6."""

from __future__ import annotations

import dataclasses
import logging
from pathlib import Path

import numpy as np
import pinocchio as pin
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import DiscreteContactApproximation, MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable, JointIndex

from afofc_drake.models.library import ERD_PACKAGE, erd_share_dir
from afofc_drake.models.two_link import ARM_CONTEXT, PAPER_ARM, TwoLinkArm, two_link_urdf
from afofc_drake.models.urdf_arm import UrdfArm, prepare_urdf
from afofc_drake.validation import InputError

# Relative to example-robot-data's `robots` folder.
ERD_ROBOTS = {
    "double_pendulum_simple": "double_pendulum_description/urdf/double_pendulum_simple.urdf",
    "double_pendulum": "double_pendulum_description/urdf/double_pendulum.urdf",
    "ur3": "ur_description/urdf/ur3_robot.urdf",
    "ur5": "ur_description/urdf/ur5_robot.urdf",
    "ur10": "ur_description/urdf/ur10_robot.urdf",
}
TWO_LINK_ROBOTS = {
    "paper-arm": PAPER_ARM,
    "paper-arm-vertical": dataclasses.replace(PAPER_ARM, vertical=True),
}
KNOWN_ROBOTS = tuple(TWO_LINK_ROBOTS) + tuple(ERD_ROBOTS)

PAPER_ARM_URDF = Path(__file__).with_name("paper_arm.urdf")


def _add_missing_actuators(plant: MultibodyPlant, effort_limits: dict | None = None) -> None:
    # URDFs without <transmission> (the double pendulums, most files of a user's own) give Drake no actuators.
    # In the file's joint order, which may differ from the velocity order: diagrams.plant maps them.
    actuated = {plant.get_joint_actuator(i).joint().index() for i in plant.GetJointActuatorIndices()}
    for i in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(i))
        if joint.num_velocities() > 0 and joint.index() not in actuated:
            limit = (effort_limits or {}).get(joint.name(), np.inf)
            plant.AddJointActuator(f"{joint.name()}_actuator", joint, effort_limit=limit)


def weld_root(plant: MultibodyPlant, model_instance) -> None:
    """Weld ``model_instance``'s root link to the world: a URDF whose root link is not ``world`` would otherwise
    get a floating base."""
    children = {plant.get_joint(j).child_body().index() for j in plant.GetJointIndices(model_instance)}
    for b in plant.GetBodyIndices(model_instance):
        if b not in children:
            plant.WeldFrames(plant.world_frame(), plant.get_body(b).body_frame())


# Discrete approximations that treat joint damping implicitly (tamsi does not: stiff damping on a light joint
# then needs a tiny step).
DISCRETE_APPROXIMATIONS = {"lagged": DiscreteContactApproximation.kLagged, "sap": DiscreteContactApproximation.kSap}


def _drake_plant(urdf_text: str | None, urdf_path: Path | None, gravity: float, time_step: float,
                 effort_limits: dict | None = None, approximation: str = "lagged"):
    if not (np.isfinite(time_step) and time_step >= 0):
        raise InputError(f"time_step must be >= 0 [s], got {time_step!r}")
    plant = MultibodyPlant(time_step=time_step)
    if time_step > 0:
        plant.set_discrete_contact_approximation(DISCRETE_APPROXIMATIONS[approximation])
        # Its step a discrete update, like the loop's holds, with its outputs computed only when read: sampled
        # output ports make the step an unrestricted update that also computes every output (reaction forces
        # included) at each tick, read or not. The loop reads its state directly, held between the steps
        # (``loop.closed_loop.add_arm_parts``).
        plant.SetUseSampledOutputPorts(False)
    parser = Parser(plant)
    if urdf_path is not None:
        parser.package_map().Add(ERD_PACKAGE, str(erd_share_dir()))
        (model,) = parser.AddModels(str(urdf_path))
    else:
        (model,) = parser.AddModelsFromString(urdf_text, "urdf")
    weld_root(plant, model)
    _free_empty_limits(plant)
    _add_missing_actuators(plant, effort_limits)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -gravity])
    plant.Finalize()
    return plant


def _free_empty_limits(plant: MultibodyPlant) -> None:
    """A joint whose position range is empty (lower >= upper) has no limits: an exporter's ``<limit lower="0"
    upper="0">`` (example-robot-data's double pendulums) means none, where Drake would hold the joint at 0 on a
    discrete plant (a continuous plant ignores limits)."""
    for index in plant.GetJointIndices():
        joint = plant.get_mutable_joint(index)
        if joint.num_positions() == 1 and not joint.position_lower_limits()[0] < joint.position_upper_limits()[0]:
            joint.set_position_limits([-np.inf], [np.inf])


def make_plant(arm: TwoLinkArm = PAPER_ARM, time_step: float = 0.0, approximation: str = "lagged") -> MultibodyPlant:
    """A finalized MultibodyPlant of ``arm`` (continuous when time_step = 0, else discrete with the
    ``approximation`` of ``DISCRETE_APPROXIMATIONS``), one actuator per joint."""
    arm.validate(ARM_CONTEXT)
    return _drake_plant(two_link_urdf(arm), None, arm.g, time_step, approximation=approximation)


def _pinocchio_from_xml(urdf: str, gravity: float) -> pin.Model:
    model = pin.buildModelFromXML(urdf)
    model.gravity.linear = np.array([0.0, 0.0, -gravity])
    return model


def make_pinocchio_model(arm: TwoLinkArm = PAPER_ARM) -> pin.Model:
    """The pinocchio.Model built from the same URDF text as make_plant(arm)."""
    arm.validate(ARM_CONTEXT)
    return _pinocchio_from_xml(two_link_urdf(arm), arm.g)


@dataclasses.dataclass
class Robot:
    """One arm loaded into both libraries.

    ``pin_to_drake_v[k]`` is the Drake velocity index of Pinocchio's velocity k, so
    ``x_pin = x_drake[pin_to_drake_v]`` (all joints here have nq = nv = 1).
    """

    name: str
    plant: MultibodyPlant
    pin_model: pin.Model
    closed_form: TwoLinkArm | None
    pin_to_drake_v: np.ndarray

    @property
    def num_joints(self) -> int:
        return self.plant.num_velocities()


def _joint_map(plant: MultibodyPlant, model: pin.Model) -> np.ndarray:
    if model.nq != model.nv:
        raise InputError(f"Pinocchio gives nq = {model.nq} != nv = {model.nv}: only revolute/prismatic joints are supported")
    order = np.empty(model.nv, dtype=int)
    for j in range(1, model.njoints):
        joint = plant.GetJointByName(model.names[j])
        order[model.joints[j].idx_v] = joint.velocity_start()
    if plant.num_velocities() != model.nv:
        raise InputError(f"Drake has {plant.num_velocities()} velocities, Pinocchio {model.nv}")
    return order


def erd_urdf_path(name: str) -> Path:
    path = erd_share_dir() / "robots" / ERD_ROBOTS[name]
    if not path.is_file():
        raise FileNotFoundError(f"model file for {name!r} not found: {path}")
    return path


def load_two_link_robot(arm: TwoLinkArm, name: str = "two-link", urdf: str | None = None,
                        time_step: float = 0.0, approximation: str = "lagged") -> Robot:
    """A ``TwoLinkArm`` in both libraries, from ``urdf`` (default: ``two_link_urdf(arm)``)."""
    arm.validate(ARM_CONTEXT)
    urdf = urdf if urdf is not None else two_link_urdf(arm)
    plant = _drake_plant(urdf, None, arm.g, time_step, approximation=approximation)
    model = _pinocchio_from_xml(urdf, arm.g)
    return Robot(name, plant, model, arm, _joint_map(plant, model))


def load_robot(name: str, time_step: float = 0.0, approximation: str = "lagged") -> Robot:
    """Load a known arm (see KNOWN_ROBOTS) into Drake and Pinocchio."""
    if name in TWO_LINK_ROBOTS:
        arm = TWO_LINK_ROBOTS[name]
        urdf = None
        if arm == PAPER_ARM:
            # The shipped file is what users load; tests check it equals two_link_urdf(PAPER_ARM).
            if not PAPER_ARM_URDF.is_file():
                raise FileNotFoundError(f"model file for {name!r} not found: {PAPER_ARM_URDF}")
            urdf = PAPER_ARM_URDF.read_text()
        return load_two_link_robot(arm, name, urdf, time_step, approximation)
    if name not in ERD_ROBOTS:
        raise InputError(f"unknown robot {name!r}; known robots: {', '.join(KNOWN_ROBOTS)}; or a URDF file "
                         "(`afofc list` shows the library's)")
    path = erd_urdf_path(name)
    plant = _drake_plant(None, path, 9.81, time_step, approximation=approximation)
    model = pin.buildModelFromUrdf(str(path))
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    return Robot(name, plant, model, None, _joint_map(plant, model))


def load_urdf_arm(config: UrdfArm, time_step: float = 0.0, approximation: str = "lagged") -> Robot:
    """Load a ``UrdfArm`` (see ``models.urdf_arm``) into Drake and Pinocchio from the same prepared text."""
    prepared = prepare_urdf(config.file, tuple(config.joints))
    plant = _drake_plant(prepared.text, None, config.gravity, time_step, prepared.effort_limits, approximation)
    model = _pinocchio_from_xml(prepared.text, config.gravity)
    return Robot(prepared.path.stem, plant, model, None, _joint_map(plant, model))


def effort_limits(plant: MultibodyPlant) -> np.ndarray:
    """Each joint's actuator effort limit [N m], in velocity order (inf for an added actuator)."""
    limits = np.full(plant.num_velocities(), np.inf)
    for i in plant.GetJointActuatorIndices():
        actuator = plant.get_joint_actuator(i)
        limits[actuator.joint().velocity_start()] = actuator.effort_limit()
    return limits


def mass_matrix_at(plant: MultibodyPlant, q) -> np.ndarray:
    """M(q) [kg m^2] of a finalized plant."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, np.asarray(q, dtype=float))
    return plant.CalcMassMatrix(context)


def gravity_at(plant: MultibodyPlant, q) -> np.ndarray:
    """G(q) [N m] of a finalized plant: the torque that holds the arm still at q."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, np.asarray(q, dtype=float))
    return -plant.CalcGravityGeneralizedForces(context)


def point_mass_gravity(plant: MultibodyPlant, q, body, mass: float) -> np.ndarray:
    """[N m] the torque that holds a point mass ``mass`` [kg] at ``body``'s origin still at q, J_v(q)^T m g (g the
    plant's gravity field), besides the arm's own ``gravity_at``. ``body`` from ``payload_body``."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, np.asarray(q, dtype=float))
    world = plant.world_frame()
    jacobian = plant.CalcJacobianTranslationalVelocity(context, JacobianWrtVariable.kV, body.body_frame(),
                                                       np.zeros(3), world, world)
    return -jacobian.T @ (mass * plant.gravity_field().gravity_vector())


def payload_body(plant: MultibodyPlant, name: str = ""):
    """The body a payload is added to: the one named ``name``, or where it is "" the last link (the child of the
    joint with the highest velocity index). InputError naming the arm's links where it has no such body."""
    if not name:
        last = max((plant.get_joint(i) for i in plant.GetJointIndices() if plant.get_joint(i).num_velocities()),
                   key=lambda joint: joint.velocity_start())
        return last.child_body()
    if not plant.HasBodyNamed(name):
        arm = plant.get_joint(JointIndex(0)).model_instance()
        links = sorted(plant.get_body(b).name() for b in plant.GetBodyIndices(arm))
        raise InputError(f"the arm has no link {name!r}; its links: {', '.join(links)}")
    return plant.GetBodyByName(name)


def joint_damping(plant: MultibodyPlant) -> np.ndarray:
    """[N m s/rad] each joint's viscous damping from the model file, in velocity order (0 where none)."""
    damping = np.zeros(plant.num_velocities())
    for index in plant.GetJointIndices():
        joint = plant.get_joint(index)
        if joint.num_velocities() == 1:
            damping[joint.velocity_start()] = joint.default_damping_vector()[0]
    return damping


def library_urdf_arms() -> list[tuple[str, int]]:
    """The example-robot-data URDF files that load as a serial arm this way: (path relative to its robots/
    folder, joint count). Each is checked by loading it into Drake and Pinocchio."""
    robots = erd_share_dir() / "robots"
    found = []
    drake_log = logging.getLogger("drake")
    level = drake_log.level
    drake_log.setLevel(logging.ERROR)  # the files' friction and mesh notes are noise here; restored below
    try:
        for path in sorted(robots.glob("*/urdf/*.urdf")):
            try:
                if prepare_urdf(str(path)).serial:
                    found.append((str(path.relative_to(robots)), load_urdf_arm(UrdfArm(file=str(path))).num_joints))
            except (InputError, RuntimeError, ValueError):  # not a fixed-base serial arm in both libraries
                continue
    finally:
        drake_log.setLevel(level)
    return found
