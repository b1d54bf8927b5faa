"""Any serial arm from a URDF file (``plant: !UrdfArm {file: PATH}``), loaded alike into Drake and Pinocchio.

The file is prepared once, as text both libraries read:
- collision and visual elements are dropped (the loop needs neither; Drake wants convex collision meshes);
- the arm is its revolute (and continuous) joints, or those ``joints`` names; every other movable joint
  (gripper fingers, prismatic joints, a floating root joint) becomes fixed at 0;
- a continuous joint becomes revolute, so that both libraries give it one position; joint friction
  attributes are dropped (neither library's dynamics model them);
- the root link is welded to the world (Drake: ``WeldFrames``; Pinocchio: a fixed base);
- each arm joint gets an actuator whose effort limit is the file's ``<limit effort>`` (inf where none).

``package://NAME/...`` URIs (read by the replay's visuals) resolve from the file's own tree (an ancestor
folder named NAME, or holding a package.xml named NAME) and from example-robot-data.
"""

import dataclasses
import xml.etree.ElementTree as ET
from pathlib import Path

from afofc_drake.models.keyed_cache import KeyedCache
from afofc_drake.models.library import ERD_PACKAGE, erd_share_dir
from afofc_drake.validation import CheckContext, InputError

ARM_JOINT_TYPES = ("revolute", "continuous")
MOVABLE_JOINT_TYPES = ("revolute", "continuous", "prismatic", "floating", "planar")


@dataclasses.dataclass
class UrdfArm:
    """The plant slot's variant from a URDF file (YAML: ``plant: !UrdfArm {file: arm.urdf}``)."""

    file: str = ""  # path of the URDF file, or a path under example-robot-data's robots/ folder
    joints: list[str] = dataclasses.field(default_factory=list)  # the arm's joints, in order; [] = every revolute one
    gravity: float = 9.81  # [m/s^2] along -z of the world

    def validate(self, context: CheckContext) -> None:
        """The file: found, a URDF, its ``joints`` there and movable."""
        prepare_urdf(self.file, tuple(self.joints), context.prefix)

    def __str__(self) -> str:
        return f"UrdfArm({self.file})"


@dataclasses.dataclass(frozen=True)
class PreparedUrdf:
    path: Path
    text: str  # the prepared URDF: no collision or visual elements, extra joints fixed
    visual_text: str  # the same with the visual elements kept, for the replay
    arm_joints: tuple[str, ...]  # in the file's order (or the ``joints`` order)
    effort_limits: dict  # joint name -> [N m] (inf where the file gives none)
    package_dirs: dict  # package name -> folder, for package:// URIs
    serial: bool  # the arm joints lie on one chain from the root (no branch carries arm joints apart)


def resolve_urdf_path(file: str) -> Path:
    """``file`` itself when it exists, else the same path under example-robot-data's robots/ folder
    (``xarm_description/urdf/xarm7.urdf``)."""
    path = Path(file)
    if path.is_file() or path.is_absolute():
        return path
    library = erd_share_dir() / "robots" / path
    return library if library.is_file() else path


def _fail(prefix: str, path, why: str) -> InputError:
    return InputError(f"{prefix}.file {str(path)!r}: {why}")


def _package_dirs(path: Path, text: str) -> dict:
    """package name -> folder for every package:// URI in ``text``: the file's own tree first, then
    example-robot-data."""
    import re

    dirs = {}
    for name in sorted(set(re.findall(r"package://([^/\"']+)/", text))):
        for folder in path.resolve().parents:
            manifest = folder / "package.xml"
            if folder.name == name or (manifest.is_file() and f"<name>{name}</name>" in manifest.read_text()):
                dirs[name] = folder
                break
        else:
            if name == ERD_PACKAGE:
                dirs[name] = erd_share_dir()
            elif (erd_share_dir() / "robots" / name).is_dir():
                dirs[name] = erd_share_dir() / "robots" / name
    return dirs


PREPARED = KeyedCache("urdf")  # (file, joints, prefix) -> its PreparedUrdf


UNREAD_JOINT_TAGS = ("safety_controller", "calibration")  # a joint's elements neither library models


def _drop_unread(root) -> None:
    """What Drake would warn of at every load (the Panda's file: each joint's ``<safety_controller>``, its fingers'
    ``<mimic>``; the Z1's and the SO-100's joint friction) and ignore: the elements neither library reads, the
    ``<mimic>`` of a joint fixed here (a joint without a degree of freedom mimics nothing) and a joint's friction (the
    plant models none: a scenario's ``friction`` adds it)."""
    for joint in root.findall("joint"):
        for tag in UNREAD_JOINT_TAGS + (("mimic",) if joint.get("type") == "fixed" else ()):
            for element in joint.findall(tag):
                joint.remove(element)
    for dynamics in root.iter("dynamics"):  # MultibodyPlant models no joint friction (nor does Pinocchio's ABA)
        dynamics.attrib.pop("friction", None)


def prepare_urdf(file: str, joints: tuple[str, ...] = (), prefix: str = "plant") -> PreparedUrdf:
    """The prepared text of ``file`` (read once per process: ``PREPARED``); InputError naming the file when it is
    missing, is not a URDF, has no revolute joint, names an unknown or non-revolute joint, or is not one tree with
    one root link."""
    return PREPARED.get(repr((file, tuple(joints), prefix)), lambda: _prepare(file, tuple(joints), prefix))


def _prepare(file: str, joints: tuple[str, ...], prefix: str) -> PreparedUrdf:
    if not file:
        raise InputError(f"{prefix}.file must name a URDF file")
    path = resolve_urdf_path(file)
    if not path.is_file():
        raise _fail(prefix, file, "no such file (nor under example-robot-data's robots/ folder)")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        line, column = err.position
        raise InputError(f"{path}:{line}:{column + 1}: not a URDF: {err}") from err
    if root.tag != "robot":
        raise _fail(prefix, path, f"not a URDF (its root element is <{root.tag}>, not <robot>)")
    for link in root.findall("link"):
        for element in link.findall("collision") + link.findall("visual"):
            link.remove(element)
    all_joints = {j.get("name"): j for j in root.findall("joint")}
    if joints:
        for name in joints:
            if name not in all_joints:
                raise _fail(prefix, path, f"has no joint {name!r} ({prefix}.joints); its joints: "
                                          f"{', '.join(all_joints)}")
            if all_joints[name].get("type") not in ARM_JOINT_TYPES:
                raise _fail(prefix, path, f"joint {name!r} ({prefix}.joints) is {all_joints[name].get('type')}, "
                                          "not revolute")
        arm = tuple(joints)
    else:
        arm = tuple(n for n, j in all_joints.items() if j.get("type") in ARM_JOINT_TYPES)
    if not arm:
        raise _fail(prefix, path, "has no revolute joint")
    limits = {}
    for name, joint in all_joints.items():
        kind = joint.get("type")
        if name in arm:
            limit = joint.find("limit")
            effort = float(limit.get("effort", "inf")) if limit is not None else float("inf")
            limits[name] = effort if effort > 0 else float("inf")
            if kind == "continuous":  # one position in both libraries (Pinocchio gives a continuous joint two)
                joint.set("type", "revolute")
                if limit is None:
                    limit = ET.SubElement(joint, "limit")
                limit.set("lower", "-1e9")
                limit.set("upper", "1e9")
                limit.set("effort", limit.get("effort", "0"))
                limit.set("velocity", limit.get("velocity", "0"))
        elif kind in MOVABLE_JOINT_TYPES:
            joint.set("type", "fixed")  # at its zero position
    _drop_unread(root)
    for transmission in root.findall("transmission"):  # the actuators come from the arm's joints alone
        root.remove(transmission)
    children = {j.find("child").get("link") for j in root.findall("joint") if j.find("child") is not None}
    roots = [link.get("name") for link in root.findall("link") if link.get("name") not in children]
    if len(roots) != 1:
        raise _fail(prefix, path, f"has {len(roots)} root links ({', '.join(roots) or 'none'}): a serial arm "
                                  "has one, which is welded to the world")
    text = ET.tostring(root, encoding="unicode")
    serial = _is_serial(root, set(arm))
    visual_root = ET.parse(path).getroot()
    for link in visual_root.findall("link"):
        for element in link.findall("collision"):
            link.remove(element)
    visual_joints = {j.get("name"): j for j in visual_root.findall("joint")}
    for name, joint in visual_joints.items():
        joint.set("type", all_joints[name].get("type"))
        if all_joints[name].find("limit") is not None and joint.find("limit") is None:
            joint.append(all_joints[name].find("limit"))
    for transmission in visual_root.findall("transmission"):
        visual_root.remove(transmission)
    _drop_unread(visual_root)
    visual_text = ET.tostring(visual_root, encoding="unicode")
    return PreparedUrdf(path, text, visual_text, arm, limits, _package_dirs(path, visual_text), serial)


def _is_serial(root: ET.Element, arm: set) -> bool:
    """No link has two child joints whose subtrees both hold arm joints."""
    children = {}
    for joint in root.findall("joint"):
        children.setdefault(joint.find("parent").get("link"), []).append(joint)

    def holds_arm(joint) -> bool:
        return joint.get("name") in arm or any(holds_arm(j) for j in children.get(joint.find("child").get("link"), []))

    return all(sum(holds_arm(j) for j in joints) <= 1 for joints in children.values())
