"""Pinocchio's inertial-parameter regressor for Slotine-Li on any arm, against Pinocchio's own M, C and g."""

import numpy as np
import pinocchio as pin
import pytest

from afofc_drake.models import TwoLinkArm, load_robot
from afofc_drake.models.plant_config import load_plant_robot
from afofc_drake.models.regressors import InertialRegressor, two_link_regressor


def _ur5():
    robot = load_robot("ur5")
    return robot, InertialRegressor(robot.pin_model, robot.pin_to_drake_v)


def test_y_pi_is_m_a_plus_christoffel_c_v_plus_g_at_random_ur5_states():
    robot, Y = _ur5()
    model, data, pi = robot.pin_model, robot.pin_model.createData(), Y.parameters()
    assert pi.size == 60
    rng = np.random.default_rng(7)
    for _ in range(10):
        q, v, v_r, a_r = rng.uniform(-3, 3, 6), rng.uniform(-2, 2, 6), rng.uniform(-2, 2, 6), rng.uniform(-5, 5, 6)
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        C = pin.computeCoriolisMatrix(model, data, q, v)
        g = pin.computeGeneralizedGravity(model, data, q)
        expected = M @ a_r + C @ v_r + g
        got = Y(q, v, v_r, a_r) @ pi
        assert np.max(np.abs(got - expected)) <= 1e-9 * np.max(np.abs(expected)), (got, expected)


def test_that_c_makes_m_dot_minus_2c_skew():
    robot, _ = _ur5()
    model, data = robot.pin_model, robot.pin_model.createData()
    rng, h = np.random.default_rng(8), 1e-6

    def mass(q):
        M = pin.crba(model, data, q)
        return np.triu(M) + np.triu(M, 1).T

    for _ in range(5):
        q, v, x = rng.uniform(-3, 3, 6), rng.uniform(-2, 2, 6), rng.normal(size=6)
        m_dot = (mass(q + h * v) - mass(q - h * v)) / (2 * h)
        C = pin.computeCoriolisMatrix(model, data, q, v)
        assert abs(x @ (m_dot - 2 * C) @ x) <= 1e-6 * np.abs(m_dot).max() * (x @ x), x @ (m_dot - 2 * C) @ x


@pytest.mark.parametrize("arm", [TwoLinkArm(l1=0.7, l2=1.2, m1=3.0, m2=1.5), TwoLinkArm(m1=2.0, vertical=True)])
def test_on_the_two_link_arm_it_agrees_with_the_closed_form_regressor(arm):
    robot = load_plant_robot(arm)
    Y = InertialRegressor(robot.pin_model, robot.pin_to_drake_v)
    rng = np.random.default_rng(9)
    for _ in range(10):
        q, v, v_r, a_r = rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 2), rng.uniform(-2, 2, 2), rng.uniform(-5, 5, 2)
        np.testing.assert_allclose(Y(q, v, v_r, a_r) @ Y.parameters(),
                                   two_link_regressor(arm, q, v, v_r, a_r) @ [arm.m1, arm.m2], rtol=1e-10, atol=1e-10)
