"""Any URDF file as the plant: the same prepared text in Drake and Pinocchio, extra joints fixed, clear errors."""

from pathlib import Path

import numpy as np
import pytest

from afofc_drake.models import UrdfArm, load_urdf_arm, plant_effort_limits, plant_num_joints
from afofc_drake.models.crosscheck import check_model
from afofc_drake.models.plant_config import PLANT_CONTEXT
from afofc_drake.models.robots import effort_limits, library_urdf_arms
from afofc_drake.models.urdf_arm import prepare_urdf
from afofc_drake.validation import InputError

XARM7 = "xarm_description/urdf/xarm7.urdf"
EXAMPLE = str(Path(__file__).resolve().parents[3] / "examples" / "three_link_arm.urdf")


def test_xarm7_loads_in_both_libraries_with_its_effort_limits_and_they_agree():
    robot = load_urdf_arm(UrdfArm(file=XARM7))
    assert robot.num_joints == 7 and robot.pin_model.nv == 7
    np.testing.assert_array_equal(effort_limits(robot.plant), [50, 50, 30, 30, 30, 20, 20])
    report = check_model(robot, samples=20, seed=1)
    assert report.ok, report.table()


def test_a_users_file_gets_actuators_and_its_finger_is_fixed():
    arm = UrdfArm(file=EXAMPLE)
    prepared = prepare_urdf(EXAMPLE)
    assert prepared.arm_joints == ("upper_arm_joint", "forearm_joint", "hand_joint")
    assert "<collision" not in prepared.text and "<visual" not in prepared.text and "<visual" in prepared.visual_text
    assert 'name="finger_joint" type="fixed"' in prepared.text
    assert plant_num_joints(arm) == 3
    np.testing.assert_array_equal(plant_effort_limits(arm), [120, 60, 20])
    robot = load_urdf_arm(arm)
    assert robot.plant.num_actuators() == 3 and check_model(robot, samples=10).ok


def test_the_joints_field_chooses_the_arm_and_fixes_the_rest():
    robot = load_urdf_arm(UrdfArm(file=XARM7, joints=["joint1", "joint2"]))
    assert robot.num_joints == 2 and robot.pin_model.nv == 2


def test_a_continuous_joint_becomes_one_revolute_position():
    robot = load_urdf_arm(UrdfArm(file="double_pendulum_description/urdf/double_pendulum_continuous.urdf"))
    assert robot.pin_model.nq == robot.pin_model.nv == 2 and robot.num_joints == 2


def test_package_uris_resolve_from_example_robot_data():
    prepared = prepare_urdf(XARM7)
    assert "package://example-robot-data/" in prepared.visual_text
    assert (prepared.package_dirs["example-robot-data"] / "robots" / XARM7).is_file()


def test_package_uris_resolve_from_the_files_own_tree(tmp_path):
    package = tmp_path / "my_arm_description"
    (package / "urdf").mkdir(parents=True)
    text = Path(EXAMPLE).read_text().replace('<box size="0.1 0.1 0.1"/>', '<mesh filename="package://my_arm_description/m.obj"/>')
    (package / "urdf" / "arm.urdf").write_text(text)
    assert prepare_urdf(str(package / "urdf" / "arm.urdf")).package_dirs == {"my_arm_description": package}


@pytest.mark.parametrize("text,why", [
    (None, "no such file"),
    ("<robot><link", "not a URDF"),
    ("<sdf version='1.7'/>", "not a URDF (its root element is <sdf>"),
    ("<robot name='r'><link name='a'/></robot>", "has no revolute joint"),
    (("<robot name='r'><link name='a'/><link name='b'/><link name='c'/><joint name='j' type='revolute'>"
      "<parent link='a'/><child link='b'/><axis xyz='0 0 1'/><limit effort='1' lower='-1' upper='1' velocity='1'/>"
      "</joint></robot>"), "has 2 root links (a, c)"),
])
def test_a_bad_file_is_one_line_naming_it(tmp_path, text, why):
    path = tmp_path / "arm.urdf"
    if text is not None:
        path.write_text(text)
    with pytest.raises(InputError) as caught:
        UrdfArm(file=str(path)).validate(PLANT_CONTEXT)
    message = str(caught.value)
    assert str(path) in message and why in message and "\n" not in message, message


def test_an_unknown_joint_name_is_named():
    with pytest.raises(InputError, match=r"has no joint 'elbow' \(plant.joints\)"):
        UrdfArm(file=XARM7, joints=["elbow"]).validate(PLANT_CONTEXT)


def test_the_library_list_holds_the_serial_arms_and_not_the_trees():
    arms = dict(library_urdf_arms())
    assert arms[XARM7] == 7 and arms["panda_description/urdf/panda.urdf"] == 7 and arms["ur_description/urdf/ur5_robot.urdf"] == 6
    assert not any(path.startswith(("talos", "anymal", "romeo", "go1")) for path in arms), sorted(arms)


@pytest.mark.parametrize("file", ["panda_description/urdf/panda.urdf", "z1_description/urdf/z1.urdf"])
def test_the_prepared_files_load_without_drakes_warnings(file, caplog):
    """The Panda's joints carry ``<safety_controller>`` and its fixed fingers ``<mimic>``, the Z1's joints friction:
    none is modelled, and each made Drake warn at every load (dozens of lines a run). The masses and joints stay."""
    import xml.etree.ElementTree as ET

    prepared = prepare_urdf(file)
    original = ET.parse(prepared.path).getroot()
    assert any(j.find("safety_controller") is not None or j.find("mimic") is not None
               or any(d.get("friction") for d in j.iter("dynamics")) for j in original.findall("joint"))
    for text in (prepared.text, prepared.visual_text):
        root = ET.fromstring(text)
        assert not [j.get("name") for j in root.findall("joint")
                    if j.find("safety_controller") is not None or (j.get("type") == "fixed" and j.find("mimic"))]
    with caplog.at_level("WARNING", logger="drake"):
        robot = load_urdf_arm(UrdfArm(file=file))
    assert not [r.getMessage() for r in caplog.records if "urdf" in r.getMessage()]
    assert robot.num_joints == 7
    report = check_model(robot, samples=5, seed=2)
    assert report.ok, report.table()
