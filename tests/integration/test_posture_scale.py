"""``controller.joint_scale.posture: reference``: the mass-matrix scale read at the reference's q_d at every
evaluation (``diagrams.posture_scale``), against Pinocchio's CRBA, and on the bench's Panda home where the scale read
at one posture loses the arm."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from afofc_drake.loop import make_state_feedback_diagram
from afofc_drake.scenario import apply_overrides, load_scenario
from afofc_drake.simulation import simulate
from afofc_drake.simulation.status import RunStatus
from afofc_drake.studies.bench import bench_cases, load_bench_spec
from afofc_drake.validation import InputError

ROOT = Path(__file__).resolve().parents[2]
XARM = "plant=!UrdfArm {file: xarm_description/urdf/xarm7.urdf}"


def test_the_following_scale_is_the_mass_matrix_at_the_reference_from_pinocchio():
    """tau = (M(q_d) + D / w) S / M_ref with Theta far outside its box (u = S, each joint's budget), M from
    Pinocchio's CRBA at the reference's q_d, which is not the centre the fixed scale reads (the sines start at the
    edge of their range), on the xArm7, whose file declares joint damping."""
    import pinocchio as pin

    from afofc_drake.models import load_urdf_arm

    scenario = load_scenario("arm-sines-output-feedback", [
        XARM, "controller.joint_scale.posture=reference", "actuation.limit=none", "sampling.period=0",
        "sampling.plant=continuous"])
    loop = make_state_feedback_diagram(dataclasses.replace(scenario, feedback="state"))
    context = loop.diagram.CreateDefaultContext()
    law = loop.subsystem("controller_law")
    law_context = law.GetMyContextFromRoot(context)
    q_d = law.GetInputPort("x_desired").Eval(law_context)[:7]
    loop.subsystem("fuzzy_controller").GetMyMutableContextFromRoot(context).SetContinuousState(np.full(25 * 7, 1e6))
    loop.subsystem("robust_term").GetMyMutableContextFromRoot(context).SetContinuousState([1e6])
    arm = load_urdf_arm(scenario.plant)
    order = arm.pin_to_drake_v  # x_pin = x_drake[order]
    M_pin = pin.crba(arm.pin_model, arm.pin_model.createData(), q_d[order])
    M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
    M = np.empty_like(M_pin)
    M[np.ix_(order, order)] = M_pin
    damping = np.array([10.0, 10.0, 5.0, 5.0, 5.0, 2.0, 2.0])  # the file's, as Drake reads it
    K = (M + np.diag(damping) / scenario.controller.joint_scale.damping_frequency) / 2.62
    assert np.array_equal(law.scale, np.eye(7))  # the law gives u; the scale follows it
    centre = make_state_feedback_diagram(dataclasses.replace(
        apply_overrides(scenario, ["controller.joint_scale.posture=centre"]), feedback="state"))
    assert np.abs(centre.subsystem("controller_law").scale - K).max() > 0.01  # read elsewhere than at the centre
    plant = loop.subsystem("plant")
    np.testing.assert_allclose(plant.get_actuation_input_port().Eval(plant.GetMyContextFromRoot(context)),
                               K @ law.limit, rtol=1e-9, atol=1e-9)


def test_on_the_panda_bench_home_with_joints_1_and_3_near_coaxial_only_the_following_scale_holds_the_arm():
    """The bench's first Panda case (q2 = 0.03 at home, crossing 0 on its first move): with K read at that home,
    M(q)^-1 K leaves I / M_ref as q2 moves, joints 1 and 3 are pushed apart and the arm is lost; with K read at
    q_d it tracks within the bench's tolerance."""
    spec = load_bench_spec(ROOT / "specs" / "bench" / "default.yaml")
    case = next(c for c in bench_cases(spec) if c.run == "panda/generic/ideal/none/000")
    third_round = ["controller.fuzzy.warm_start=false", "controller.robust.eps0=0.006",
                   "controller.joint_scale.load_margin=1.5",
                   "controller.joint_scale.damping_frequency=100.0"]  # the scale alone changed
    following = apply_overrides(case.scenario, [*third_round, "controller.joint_scale.posture=reference"])
    fixed = apply_overrides(case.scenario, [*third_round, "controller.joint_scale.posture=centre"])
    assert abs(following.home[1]) < 0.05
    held, lost = simulate(following), simulate(fixed)
    assert lost.status == RunStatus.LOST, lost.message
    assert held.status == RunStatus.OK, held.message
    assert max(held.metrics.steady_rms_error) <= spec.tolerance, held.metrics.steady_rms_error


@pytest.mark.parametrize("override,field", [
    ("controller.joint_scale.posture=here", "controller.joint_scale.posture must be one of"),
    ("controller.joint_scale.source=per_unit_inertia", "posture: reference is read with source: per_unit_mass"),
])
def test_a_bad_posture_names_the_field(override, field):
    with pytest.raises(InputError, match=field):
        load_scenario("arm-sines-output-feedback", ["controller.joint_scale.posture=reference", override])
