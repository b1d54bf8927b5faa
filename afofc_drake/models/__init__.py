"""The arm and its dynamics: the closed form, URDF files, loading into Drake and Pinocchio, the cross-check, the
regressors, and the plant: slot's variants (``TwoLinkArm``, ``LibraryRobot``, ``UrdfArm``).

Knows nothing of the controller's blocks; ``plant_config.plant_home`` reads the reference's range (``laws``) only
to choose an arm's home posture.
"""

from afofc_drake.models.plant_config import (
    LibraryRobot,
    PlantConfig,
    make_loop_plant,
    plant_effort_limits,
    plant_num_joints,
)
from afofc_drake.models.robots import KNOWN_ROBOTS, Robot, load_robot, load_urdf_arm, make_pinocchio_model, make_plant
from afofc_drake.models.two_link import PAPER_ARM, TwoLinkArm
from afofc_drake.models.urdf_arm import UrdfArm

__all__ = [
    "KNOWN_ROBOTS",
    "PAPER_ARM",
    "LibraryRobot",
    "PlantConfig",
    "Robot",
    "TwoLinkArm",
    "UrdfArm",
    "load_robot",
    "load_urdf_arm",
    "make_loop_plant",
    "make_pinocchio_model",
    "make_plant",
    "plant_effort_limits",
    "plant_num_joints",
]
