"""``controller.fuzzy.warm_start``: Theta(0) from the model, so that the first torque holds the arm where it and the
reference start at rest; against Pinocchio's gravity, in each of the controller's forms."""

import numpy as np
import pytest

from afofc_drake.laws.adaptation import constant_columns, warm_consequents
from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import make_simulator
from afofc_drake.validation import InputError

XARM = "plant=!UrdfArm {file: xarm_description/urdf/xarm7.urdf}"


def test_the_warm_consequents_are_the_holding_torque_over_the_budget_within_the_box():
    np.testing.assert_array_equal(warm_consequents([10.0, -300.0, 3.0], [2.0, 1.0, 1.0], -95.0, 95.0),
                                  [5.0, -95.0, 3.0])
    np.testing.assert_array_equal(constant_columns([1.0, 2.0], 3), [1.0, 1.0, 1.0, 2.0, 2.0, 2.0])


@pytest.mark.parametrize("form", [[], ["controller.fused=false"], ["sampling.period=0", "sampling.plant=continuous"],
                                  ["controller.joint_scale.posture=centre"]],
                         ids=["sampled", "unfused", "continuous", "scale-at-centre"])
def test_the_first_torque_is_the_gravity_at_home_from_pinocchio(form):
    """tau(0) = K(q_home) clip(b c) = G(q_home): G from Pinocchio (RNEA at rest), on the xArm7 from its sines'
    start (the edge of their range, not the centre where a fixed scale reads the arm)."""
    import pinocchio as pin

    from afofc_drake.models import load_urdf_arm

    scenario = load_scenario("arm-sines-output-feedback", [XARM, "actuation.limit=none",
                                                           "controller.fuzzy.warm_start=true", *form])
    loop = make_closed_loop_diagram(scenario)
    simulator = make_simulator(loop, scenario)  # the holds' and integrators' initial values set
    plant = loop.subsystem("plant")
    tau = plant.get_actuation_input_port().Eval(plant.GetMyContextFromRoot(simulator.get_context()))
    arm = load_urdf_arm(scenario.plant)
    order = arm.pin_to_drake_v
    home = np.asarray(scenario.home)
    gravity = np.empty(7)
    gravity[order] = pin.computeGeneralizedGravity(arm.pin_model, arm.pin_model.createData(), home[order])
    assert np.abs(gravity).max() > 1.0  # the start needs a torque
    np.testing.assert_allclose(tau, gravity, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("preset,override,field", [
    ("arm-sines-output-feedback", ["controller.fuzzy.theta0=1.0"], "controller.fuzzy.theta0 is not read"),
    ("panda-output-feedback", [], "gravity would count twice"),
])
def test_a_warm_start_that_cannot_apply_names_its_field(preset, override, field):
    with pytest.raises(InputError, match=field):
        load_scenario(preset, ["controller.fuzzy.warm_start=true", *override])
