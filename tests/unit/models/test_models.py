"""The arm three ways: closed form, Pinocchio, Drake; and clear errors for bad models."""

import dataclasses
import json

import numpy as np
import pytest

from afofc_drake.cli import main
from afofc_drake.models import robots as robots_mod
from afofc_drake.models.crosscheck import check_model
from afofc_drake.models.robots import (
    ERD_ROBOTS,
    KNOWN_ROBOTS,
    PAPER_ARM_URDF,
    load_robot,
    make_pinocchio_model,
    make_plant,
    point_mass_gravity,
)
from afofc_drake.models.two_link import PAPER_ARM, TwoLinkArm, two_link_urdf
from afofc_drake.validation import InputError


def _failed_rows(report):
    return [f"{r.quantity} {r.pair}: {r.max_abs_diff:.3e} vs tol {r.tolerance:.1e}" for r in report.rows if not r.ok]


@pytest.mark.parametrize("name", ["paper-arm", "paper-arm-vertical", "double_pendulum_simple", "ur5"])
def test_cross_check_passes_at_200_random_states(name):
    report = check_model(load_robot(name), samples=200, seed=1)
    assert report.ok, f"{name}: " + "; ".join(_failed_rows(report))
    pairs = {(r.quantity, r.pair) for r in report.rows}
    assert ("M", "pinocchio-drake") in pairs and ("M'-2C", "skew (N + N^T)") in pairs
    if name.startswith("paper-arm"):
        for q in ("M", "Cv", "G"):
            assert (q, "closed-drake") in pairs and (q, "closed-pinocchio") in pairs


def test_paper_C_is_not_christoffel_but_Cv_agrees():
    import pinocchio as pin

    robot = load_robot("paper-arm")
    data = robot.pin_model.createData()
    q, v = np.array([0.3, 1.1]), np.array([0.7, -1.9])
    C_pin = pin.computeCoriolisMatrix(robot.pin_model, data, q, v)
    C_paper = PAPER_ARM.coriolis_matrix(q, v)
    assert np.max(np.abs(C_pin - C_paper)) > 0.1
    np.testing.assert_allclose(C_pin @ v, C_paper @ v, atol=1e-12)


def test_paper_arm_values_at_hand_computed_state():
    # q2 = pi/2: cos = 0, sin = 1; t1 = t2 = 4.
    q, v = np.array([0.0, np.pi / 2]), np.array([1.0, 2.0])
    np.testing.assert_allclose(PAPER_ARM.mass_matrix(q), [[12.0, 4.0], [4.0, 4.0]], atol=1e-12)
    # C v = [-2 t2 s2 q1' q2' - t2 s2 q2'^2, t2 s2 q1'^2] = [-16 - 16, 4]
    np.testing.assert_allclose(PAPER_ARM.bias(q, v), [-32.0, 4.0], atol=1e-12)
    assert PAPER_ARM.theta1 == PAPER_ARM.theta2 == 4.0
    np.testing.assert_array_equal(PAPER_ARM.gravity(q), [0.0, 0.0])
    vertical = dataclasses.replace(PAPER_ARM, vertical=True)
    # q = 0: both links horizontal, G = [(m1+m2) g l1 + m2 g l2, m2 g l2]
    np.testing.assert_allclose(vertical.gravity([0.0, 0.0]), [12 * 9.81, 4 * 9.81])


def test_cross_check_fails_on_wrong_model():
    wrong = TwoLinkArm(m2=PAPER_ARM.m2 * 1.01)
    robot = load_robot("paper-arm")
    robot.closed_form = wrong  # closed form of a 1 % heavier m2 against the true URDF
    report = check_model(robot, samples=20, seed=0)
    assert not report.ok
    failed = {r.pair for r in report.rows if not r.ok}
    assert {"closed-drake", "closed-pinocchio"} <= failed
    assert not any(r.pair == "pinocchio-drake" and not r.ok for r in report.rows)


def test_damping_is_accounted_for_in_forward_dynamics():
    robot = load_robot("double_pendulum_simple")
    assert np.all(robot.pin_model.damping > 0), "this robot's URDF has joint damping"
    assert robot.plant.num_actuators() == 2, "actuators added for joints without transmissions"
    robot.pin_model.damping[:] = 0.0  # forget the damping on the Pinocchio side
    report = check_model(robot, samples=10, seed=0)
    assert [r.pair for r in report.rows if not r.ok and r.quantity == "qdd"] == ["pinocchio-drake"]


def test_make_plant_and_pinocchio_model_from_one_arm():
    arm = TwoLinkArm(l1=0.7, l2=0.4, m1=2.0, m2=1.5, vertical=True)
    plant, model = make_plant(arm), make_pinocchio_model(arm)
    assert plant.is_finalized() and plant.num_actuators() == 2 and plant.num_positions() == 2
    assert model.nq == 2 and model.nv == 2
    robot = robots_mod.Robot("custom", plant, model, arm, np.arange(2))
    report = check_model(robot, samples=50, seed=3)
    assert report.ok, "; ".join(_failed_rows(report))
    assert make_plant(time_step=1e-3).time_step() == 1e-3


def test_shipped_paper_arm_file_is_the_generated_urdf():
    assert PAPER_ARM_URDF.read_text() == two_link_urdf(PAPER_ARM)


def test_ur5_has_six_actuated_joints_and_fixed_base():
    robot = load_robot("ur5")
    assert robot.num_joints == 6 and robot.plant.num_actuators() == 6
    assert robot.plant.num_positions() == 6  # no floating base (would add 7)


@pytest.mark.parametrize("field,value", [("l1", 0.0), ("l2", -1.0), ("m1", 0.0), ("m2", float("nan")),
                                         ("l1", float("inf"))])
def test_bad_arm_values_name_the_field(field, value):
    with pytest.raises(InputError, match=f"TwoLinkArm.{field}"):
        TwoLinkArm(**{field: value})


def test_unknown_robot_lists_known_ones():
    with pytest.raises(InputError) as info:
        load_robot("ur42")
    for name in KNOWN_ROBOTS:
        assert name in str(info.value)


def test_missing_model_file_names_the_file(monkeypatch, tmp_path):
    monkeypatch.setitem(ERD_ROBOTS, "ur5", "ur_description/urdf/nope.urdf")
    with pytest.raises(FileNotFoundError, match="nope.urdf"):
        load_robot("ur5")
    monkeypatch.setattr(robots_mod, "PAPER_ARM_URDF", tmp_path / "gone.urdf")
    with pytest.raises(FileNotFoundError, match="gone.urdf"):
        load_robot("paper-arm")


def test_cli_check_model_exit_codes_and_json(tmp_path, capsys):
    out = tmp_path / "report.json"
    assert main(["check-model", "paper-arm", "--samples", "20", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert report["ok"] and report["robot"] == "paper-arm" and report["samples"] == 20
    assert "PASS" in capsys.readouterr().out
    assert main(["check-model", "nope"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "unknown robot 'nope'" in err and "Traceback" not in err


def test_a_joint_with_an_empty_range_has_no_limits_and_a_real_range_is_kept():
    """double_pendulum_simple's URDF writes lower = upper = 0 (no limits): Drake would hold such a joint at 0 on a
    discrete plant. The UR5's ranges are kept as the file gives them."""
    from afofc_drake.models.plant_config import LibraryRobot, make_loop_plant

    free = make_loop_plant(LibraryRobot(name="double_pendulum_simple"), time_step=0.001)
    assert np.all(free.GetPositionLowerLimits() == -np.inf) and np.all(free.GetPositionUpperLimits() == np.inf)
    ur5 = make_loop_plant(LibraryRobot(name="ur5"))
    assert np.allclose(ur5.GetPositionUpperLimits(), [6.28, 6.28, 3.14, 6.28, 6.28, 6.28], atol=0.01)


def test_a_point_mass_at_the_elbow_holds_as_the_heavier_first_link():
    """``point_mass_gravity``: 1 kg at link 2's origin (the elbow) is the vertical TwoLinkArm with m1 + 1 (its point
    mass sits at the tip of link 1), so its gravity adds exactly the difference of the two closed forms."""
    arm = TwoLinkArm(vertical=True)
    plant = make_plant(arm)
    heavier = TwoLinkArm(m1=arm.m1 + 1.0, vertical=True)
    for q in ([0.3, -0.7], [1.2, 2.0], [-2.0, 0.4]):
        extra = point_mass_gravity(plant, q, plant.GetBodyByName("link2"), 1.0)
        np.testing.assert_allclose(extra, heavier.gravity(np.array(q)) - arm.gravity(np.array(q)), atol=1e-12)
        assert extra[1] == 0.0 and abs(extra[0]) > 0.1  # on the axis of joint 2: only joint 1 holds it
