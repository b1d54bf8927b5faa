"""The arm and its dynamics: closed form, URDF, loading into Drake and Pinocchio, the cross-check.

Knows nothing of control.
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
