"""Any arm, any controller: the plant slot, the per-joint rule base, the controller slot's contract,
actuation, the UR5 and double-pendulum presets, and bad input for arms of other sizes."""

import dataclasses
import textwrap
from pathlib import Path

import numpy as np
import pytest
from pydrake.systems.primitives import MatrixGain

from afofc_drake.laws.fuzzy import (
    MAX_FULL_GRID_RULES,
    FuzzyBasis,
    PerJointBasis,
    make_rule_base,
    paper_position_sets,
    paper_velocity_sets,
)
from afofc_drake.loop import make_output_feedback_diagram, make_state_feedback_diagram
from afofc_drake.models import LibraryRobot, Robot, TwoLinkArm, load_robot, make_pinocchio_model, make_plant
from afofc_drake.models.crosscheck import _Evaluators
from afofc_drake.results import load_result
from afofc_drake.scenario import FuzzyConfig, JointScaleConfig, apply_overrides, check_scenario, load_scenario
from afofc_drake.simulation import simulate
from afofc_drake.systems import AdaptiveFuzzyController
from afofc_drake.validation import InputError

UR5_HOME = [0.0, -1.57, 1.57, -1.57, -1.57, 0.0]
UR5_EFFORT = [150.0, 150.0, 150.0, 28.0, 28.0, 28.0]


@pytest.fixture(scope="module")
def ur5():
    return load_scenario("ur5-output-feedback")


def test_models_is_a_package_exporting_the_arm_api():
    from afofc_drake import models

    assert models.__file__.endswith("__init__.py")
    for name in ("TwoLinkArm", "make_plant", "make_pinocchio_model", "load_robot"):
        assert name in models.__all__
    assert make_plant(TwoLinkArm(m2=5.0)).num_velocities() == make_pinocchio_model(TwoLinkArm(m2=5.0)).nv == 2


def test_per_joint_basis_rows_equal_a_two_input_grid_per_joint():
    home = np.array(UR5_HOME)
    dut = PerJointBasis(6, home)
    assert dut.num_rules == 25 and dut.num_inputs == 12
    rng = np.random.default_rng(4)
    for _ in range(5):
        x = np.concatenate([home + rng.uniform(-1.2, 1.2, 6), rng.uniform(-2, 2, 6)])
        xi = dut(x)
        assert xi.shape == (6, 25)
        np.testing.assert_allclose(xi.sum(axis=1), 1.0, rtol=1e-13)
        for j in range(6):
            own = FuzzyBasis([paper_position_sets(home[j]), paper_velocity_sets()])
            np.testing.assert_allclose(xi[j], own(np.array([x[j], x[6 + j]])), rtol=1e-12, atol=1e-300)


def test_full_grid_is_capped_and_per_joint_grows_linearly():
    assert make_rule_base("full", 3).num_rules == MAX_FULL_GRID_RULES
    with pytest.raises(InputError, match=r"fuzzy.rule_base.*244140625 rules.*per_joint"):
        make_rule_base("full", 6)
    with pytest.raises(InputError, match="fuzzy.rule_base must be one of"):
        make_rule_base("tree", 2)
    for n in (1, 2, 6, 7):
        assert make_rule_base("per_joint", n).num_rules * n == 25 * n


def test_fuzzy_controller_with_a_per_joint_basis_matches_its_formula():
    n = 3
    basis = PerJointBasis(n)
    params = FuzzyConfig(gamma=20.0, lo=-1.0, hi=2.0, delta=0.1, rule_base="per_joint")
    dut = AdaptiveFuzzyController(basis, params, n)
    context = dut.CreateDefaultContext()
    rng = np.random.default_rng(5)
    theta = rng.uniform(-1.1, 2.1, 25 * n)
    x, s = rng.normal(size=2 * n), rng.normal(size=n)
    context.SetContinuousState(theta)
    dut.GetInputPort("x").FixValue(context, x)
    dut.GetInputPort("s").FixValue(context, s)
    Xi, columns = basis(x), theta.reshape(n, 25)
    np.testing.assert_allclose(dut.GetOutputPort("tau_d").Eval(context), [columns[j] @ Xi[j] for j in range(n)],
                               rtol=1e-12)
    from afofc_drake.laws.adaptation import project

    expected = project(theta, 20.0 * (s[:, None] * Xi).reshape(-1), -1.0, 2.0, 0.1)
    np.testing.assert_allclose(dut.EvalTimeDerivatives(context).CopyToVector(), expected, rtol=1e-12)


def test_library_robot_in_the_plant_slot_starts_at_home_with_the_urdf_limits(ur5):
    loop = make_output_feedback_diagram(ur5)
    assert loop.num_joints == 6
    names = {s.get_name() for s in loop.diagram.GetSystems()}
    assert {"plant", "reference", "observer", "fuzzy_controller", "robust_term", "controller_law",
            "actuator_limit"} <= names
    assert not np.array_equal(loop.subsystem("controller_law").scale, np.eye(6))  # the UR5's per-joint scale
    context = loop.diagram.CreateDefaultContext()
    plant = loop.subsystem("plant")
    np.testing.assert_array_equal(plant.GetPositions(plant.GetMyContextFromRoot(context)), UR5_HOME)
    limit = loop.subsystem("actuator_limit")
    limit_context = limit.GetMyContextFromRoot(context)
    limit.get_input_port().FixValue(limit_context, np.full(6, 1e3))
    np.testing.assert_array_equal(limit.get_output_port().Eval(limit_context), UR5_EFFORT)
    # per-joint rule base: 25 rules a joint, 150 consequents in all
    assert loop.subsystem("fuzzy_controller").get_output_port().size() == 150


def test_joint_scale_from_home_inertia_scales_the_torque_budget(ur5):
    home_inertia = dataclasses.replace(ur5.controller, joint_scale=JointScaleConfig(source="home_inertia"))
    loop = make_state_feedback_diagram(dataclasses.replace(
        ur5, controller=home_inertia, actuation=dataclasses.replace(ur5.actuation, limit="none")))
    robot = load_robot("ur5")
    context = robot.plant.CreateDefaultContext()
    robot.plant.SetPositions(context, UR5_HOME)
    inertia = np.diag(robot.plant.CalcMassMatrix(context))
    S = ur5.controller.fuzzy.torque_bound() + ur5.controller.robust.torque_bound()
    np.testing.assert_allclose(loop.joint_torque_bound, S * inertia / inertia.max(), rtol=1e-12)
    # Theta far outside its box: the torque is clipped at S, then scaled per joint
    context = loop.diagram.CreateDefaultContext()
    loop.subsystem("fuzzy_controller").GetMyMutableContextFromRoot(context).SetContinuousState(np.full(150, 1e4))
    plant = loop.subsystem("plant")
    tau = plant.get_actuation_input_port().Eval(plant.GetMyContextFromRoot(context))
    np.testing.assert_allclose(tau, S * inertia / inertia.max(), rtol=1e-12)
    assert max(loop.joint_torque_bound) <= min(UR5_EFFORT[:3]) and np.all(np.array(loop.joint_torque_bound) <= UR5_EFFORT)


def test_the_mass_matrix_scale_is_one_matrix_gain_that_makes_the_input_matrix_a_multiple_of_the_identity_at_home():
    """``per_unit_mass_matrix``: the controller's scale is K = (M(q_home) + D / w) / M_ref, recomputed here with
    Pinocchio (CRBA); with w = 0, M(q_home)^-1 K = I / M_ref. Theta far outside its box: tau = K S, S each joint's
    budget, every S_j within effort_j / K_jj and above the load u = K^-1 tau the budget rule asks for."""
    import pinocchio as pin

    from afofc_drake.models.plant_config import plant_effort_limits

    xarm = "plant=!UrdfArm {file: xarm_description/urdf/xarm7.urdf}"
    scenario = load_scenario("arm-output-feedback", [xarm, "actuation.limit=none", "sampling.period=0",
                                                     "sampling.plant=continuous",  # Theta a continuous state
                                                     "controller.joint_scale.posture=centre",  # K read at home
                                                     "controller.joint_scale.damping_frequency=20.0"])
    assert scenario.controller.joint_scale.source == "per_unit_mass_matrix"
    loop = make_state_feedback_diagram(dataclasses.replace(scenario, feedback="state"))
    law = loop.subsystem("controller_law")
    K = law.scale
    from afofc_drake.models import load_urdf_arm

    arm = load_urdf_arm(scenario.plant)
    order = arm.pin_to_drake_v  # x_pin = x_drake[order]
    M_pin = pin.crba(arm.pin_model, arm.pin_model.createData(), np.asarray(scenario.home)[order])
    M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
    M = np.empty_like(M_pin)
    M[np.ix_(order, order)] = M_pin
    damping = np.array([10.0, 10.0, 5.0, 5.0, 5.0, 2.0, 2.0])  # the file's, as Drake reads it
    np.testing.assert_allclose(K, (M + np.diag(damping) / 20.0) / 2.62, rtol=1e-9, atol=1e-12)
    w0 = make_state_feedback_diagram(apply_overrides(scenario, ["controller.joint_scale.damping_frequency=0"]))
    np.testing.assert_allclose(np.linalg.solve(M, w0.subsystem("controller_law").scale), np.eye(7) / 2.62, atol=1e-9)
    context = loop.diagram.CreateDefaultContext()
    loop.subsystem("fuzzy_controller").GetMyMutableContextFromRoot(context).SetContinuousState(
        np.full(25 * 7, 1e6))
    plant = loop.subsystem("plant")
    budget = law.limit  # where Theta far outside its box saturates every joint
    np.testing.assert_allclose(plant.get_actuation_input_port().Eval(plant.GetMyContextFromRoot(context)),
                               K @ budget, rtol=1e-12)
    assert np.all(budget <= plant_effort_limits(scenario.plant) / np.diag(K) * (1 + 1e-12)), budget


@pytest.mark.parametrize("override,field", [
    ("controller.joint_scale.damping_frequency=-1", "controller.joint_scale.damping_frequency"),
    ("controller.joint_scale.effort_margin=0.1", "effort_margin is not read with source: per_unit_mass_matrix"),
    ("controller.joint_scale.rated_payload=-1", r"^controller\.joint_scale\.rated_payload must be >= 0"),
    ("controller.joint_scale.rated_payload_body=hand",
     r"^controller\.joint_scale\.rated_payload_body: the arm has no link 'hand'; its links: "),
])
def test_bad_mass_matrix_scale_input_names_the_field(override, field):
    with pytest.raises(InputError, match=field):
        load_scenario("arm-output-feedback", [override])


@pytest.mark.parametrize("rated", [0.0, 2.0])
def test_the_ur5_budgets_cover_twice_the_load_from_pinocchio_plus_a_tenth_of_the_effort(ur5, rated):
    """The budget rule, against the load recomputed with Pinocchio: B_j = min(max(k_j S, 2 load_j + 0.1 limit_j),
    limit_j), load_j = max |g_j| over the reference's corners + M_jj x its peak acceleration (no damping here); with
    ``rated_payload`` m, g holds m at the last link's origin too (J^T m g, the last joint's Jacobian)."""
    import pinocchio as pin

    model = load_robot("ur5").pin_model
    data = model.createData()
    home, a, wn = np.array(UR5_HOME), np.array(ur5.reference.amplitude), ur5.reference.wn

    def holding(q):
        pin.computeJointJacobians(model, data, q)
        jacobian = pin.getJointJacobian(model, data, model.njoints - 1, pin.LOCAL_WORLD_ALIGNED)[:3]
        return pin.computeGeneralizedGravity(model, data, q) + jacobian.T @ [0.0, 0.0, rated * 9.81]

    gravity = np.max([np.abs(holding(q)) for q in (home - a, home, home + a)], axis=0)
    inertia = np.diag(pin.crba(model, data, home))
    load = gravity + inertia * 2 * a * wn**2
    k = inertia / 2.62
    S = ur5.controller.fuzzy.torque_bound() + ur5.controller.robust.torque_bound()
    expected = np.minimum(np.maximum(k * S, 2 * load + 0.1 * np.array(UR5_EFFORT)), UR5_EFFORT)
    scenario = load_scenario("ur5-output-feedback", [f"controller.joint_scale.rated_payload={rated}"])
    loop = make_output_feedback_diagram(scenario)
    np.testing.assert_allclose(loop.joint_torque_bound, expected, rtol=1e-6,
                               err_msg="the budget is not 2 x load + 10 % of the effort limit, capped by it")
    # The comparison's disturbance (5 % of each effort limit) is within every joint's budget, the wrist's too.
    assert np.all(np.array(loop.joint_torque_bound) > 2 * 0.05 * np.array(UR5_EFFORT))
    if rated:  # the elbow's budget, set by the load, grows with the payload's gravity (the shoulder's is at its limit)
        unloaded = make_output_feedback_diagram(ur5).joint_torque_bound
        assert loop.joint_torque_bound[2] > 1.2 * unloaded[2]


def test_a_python_controller_fills_the_slot_without_touching_the_fuzzy_builder(tmp_path):
    """A PD law made of Drake primitives, in a file of the user's, plugged in through the slot's contract."""
    factory = tmp_path / "pd_test.py"
    factory.write_text(textwrap.dedent("""
        import numpy as np
        from pydrake.systems.primitives import MatrixGain, Multiplexer
        from afofc_drake.diagrams.controllers import ControllerOutputs

        def make(kp, kd):
            def add(*, builder, inputs):
                n = inputs.num_joints
                KP, KD = np.diag(kp), np.diag(kd)
                signals = builder.AddNamedSystem("pd_inputs", Multiplexer([2 * n, n, n]))
                builder.Connect(inputs.x_desired, signals.get_input_port(0))
                builder.Connect(inputs.q, signals.get_input_port(1))
                builder.Connect(inputs.v, signals.get_input_port(2))
                pd = builder.AddNamedSystem("pd", MatrixGain(np.hstack([KP, KD, -KP, -KD])))  # KP e1 + KD e2
                builder.Connect(signals.get_output_port(), pd.get_input_port())
                return ControllerOutputs(pd.get_output_port(), np.full(n, np.inf))
            return add
        """))
    controller = f"controller=!Python {{factory: '{factory}:make', params: {{kp: [4000, 4000], kd: [400, 400]}}}}"
    scenario = load_scenario("paper-state-feedback", [controller, "duration=2", "steady_start=1"])
    loop = make_state_feedback_diagram(scenario)
    names = {s.get_name() for s in loop.diagram.GetSystems()}
    assert "pd" in names and "fuzzy_controller" not in names and "observer" not in names
    result = simulate(loop)  # the loop as built
    assert set(result.arrays) >= {"t", "q", "v", "q_desired", "tau"} and "theta_min" not in result.arrays
    # a stiff PD on the paper arm tracks the slow reference to a few hundredths of a radian
    assert 1e-4 < max(result.metrics.max_error) < 0.1, result.metrics.max_error


@pytest.mark.parametrize("override,field", [
    ("plant=!LibraryRobot {name: ur7}", "plant.name"),
    ("plant=!LibraryRobot {name: ur5}", "reference.amplitude must have 6"),
    ("controller.fuzzy.rule_base=tree", "controller.fuzzy.rule_base"),
    ("controller=!Mpc {}", "controller: unknown tag !Mpc"),
    ("controller=pd", "controller=!Pd"),
    ("actuation.limit=urdf", "actuation.limit"),
    ("actuation.limit=listed", "actuation.values must have 2"),
    ("controller.joint_scale.source=listed", "controller.joint_scale.values must have 2"),
    ("controller.joint_scale.source=inertia", "controller.joint_scale.source"),
    ("reference.offset=[0.1, 0.2, 0.3]", "reference.offset must have 2"),
])
@pytest.mark.usefixtures("no_diagram_build")
def test_bad_arm_input_is_rejected_naming_the_field_before_any_build(override, field):
    with pytest.raises(InputError, match=field):
        simulate(apply_overrides(load_scenario("paper-output-feedback"), [override]))


@pytest.mark.parametrize("override,field", [
    ("controller.gains.KP=[150, 150]", "controller.gains.KP must have 6"),
    ("controller.gains.Q=[1, 1, 1, 1]", "controller.gains.Q must have 12"),
    ("observer.H1=[1, 1]", "observer.H1"),
    ("controller.fuzzy.rule_base=full", "244140625 rules"),
    ("reference.amplitude=[0.5, 0.5, 0.5]", "reference.amplitude must have 6"),
])
def test_ur5_with_two_joint_sizes_is_rejected_naming_the_field(ur5, override, field):
    with pytest.raises(InputError, match=field):
        check_scenario(apply_overrides(ur5, [override]))


def test_overrides_edit_the_current_plant_variant():
    scenario = load_scenario("paper-output-feedback", ["plant.m2=5"])
    assert scenario.plant == TwoLinkArm(m2=5.0)
    scenario = apply_overrides(scenario, ["plant=!LibraryRobot {name: ur5}", "plant.name=ur10"])
    assert scenario.plant == LibraryRobot(name="ur10")


@pytest.mark.slow
def test_ur5_output_feedback_meets_its_target_and_its_plant_is_pinocchios(ur5):
    run = simulate(ur5)
    a, m = run.arrays, run.to_dict()
    assert all(np.all(np.isfinite(v)) for v in a.values())
    assert max(m["steady_rms_error"]) <= 0.002, m["steady_rms_error"]
    assert np.all(np.array(m["peak_torque"]) <= UR5_EFFORT), m["peak_torque"]
    f = ur5.controller.fuzzy
    assert f.lo - f.delta - 1e-9 <= a["theta_min"].min() and a["theta_max"].max() <= f.hi + f.delta + 1e-9
    # The loop's plant at the logged states against Pinocchio's forward dynamics (ABA) of the same URDF.
    loop = make_output_feedback_diagram(ur5)
    library = load_robot("ur5")
    evaluators = _Evaluators(Robot("ur5", loop.subsystem("plant"), library.pin_model, None, library.pin_to_drake_v))
    worst = 0.0
    for k in range(0, len(a["t"]), 40):
        drake = evaluators.drake_qdd(a["q"][k], a["v"][k], a["tau"][k])
        pin_qdd = evaluators.pinocchio_qdd(a["q"][k], a["v"][k], a["tau"][k])
        worst = max(worst, np.max(np.abs(drake - pin_qdd)) / max(1.0, np.max(np.abs(pin_qdd))))
    assert worst < 1e-9, f"loop plant vs Pinocchio ABA: {worst:.2e}"


@pytest.mark.slow
def test_ur5_fixed_step_run_matches_an_error_controlled_one(ur5):
    """The preset's fixed 5 ms RK3 steps against RK3 with error control at accuracy 1e-6."""
    fine = apply_overrides(ur5, ["simulator.use_error_control=true", "simulator.accuracy=1e-6",
                                 "simulator.max_step_size=0.01", "duration=8", "steady_start=4"])
    coarse = apply_overrides(ur5, ["duration=8", "steady_start=4"])
    q_fine, q_coarse = simulate(fine).arrays["q"], simulate(coarse).arrays["q"]
    err = np.max(np.abs(q_fine - q_coarse))
    assert err < 1e-4, f"max |q_fixed - q_controlled| = {err:.2e} rad"


@pytest.mark.slow
def test_double_pendulum_output_feedback_runs_and_saves(tmp_path):
    from afofc_drake.cli import main

    assert main(["run", "double-pendulum-output-feedback", "--out", str(tmp_path / "dp")]) == 0
    result = load_result(tmp_path / "dp")
    assert result.arrays["q"].shape[1] == 2 and np.all(np.isfinite(result.arrays["q"]))
    assert isinstance(result.scenario.plant, LibraryRobot)
    assert max(result.metrics.steady_rms_error) <= DOUBLE_PENDULUM_TARGET, result.metrics.steady_rms_error


DOUBLE_PENDULUM_TARGET = 0.01  # [rad] steady RMS on every joint (measured: 0.0051, 0.0033)


def test_replays_of_library_arms_embed_their_geometry():
    from afofc_drake.pages.replay import _simple_geometry, replay_html, visual_urdf

    t = np.linspace(0.0, 0.2, 6)
    q = np.tile(UR5_HOME, (6, 1))
    page = replay_html(LibraryRobot("ur5"), t, q, q + 0.1)
    assert "<collision" not in visual_urdf(LibraryRobot("ur5")) and len(page) > 5e6  # the COLLADA meshes, embedded
    small = replay_html(LibraryRobot("double_pendulum_simple"), t, np.zeros((6, 2)), np.zeros((6, 2)))
    assert 1e5 < len(small) < len(page)
    # where Drake cannot read a mesh format, spheres stand in
    fallback = _simple_geometry('<visual><geometry><mesh filename="package://x/y.abc"/></geometry></visual>')
    assert "<mesh" not in fallback and '<sphere radius="0.04"/>' in fallback


def _reordered_arm(tmp_path, transmissions: bool) -> Path:
    """The three-link example with its joints declared child first (Drake's joint order is then the reverse of
    the tree's velocity order) and, with ``transmissions``, one transmission a joint, also child first."""
    import re

    text = (Path(__file__).resolve().parents[2] / "examples" / "three_link_arm.urdf").read_text()
    joints = re.findall(r"  <joint name=\"(?:upper_arm|forearm|hand)_joint\".*?</joint>\n", text)
    for joint in joints:
        text = text.replace(joint, "")
    extra = "".join(reversed(joints))
    if transmissions:
        extra += "".join(f'  <transmission name="{j}_tr"><type>transmission_interface/SimpleTransmission</type>'
                         f'<joint name="{j}"/><actuator name="{j}_motor"/></transmission>\n'
                         for j in ("hand_joint", "forearm_joint", "upper_arm_joint"))
    path = tmp_path / ("with_transmissions.urdf" if transmissions else "reordered.urdf")
    path.write_text(text.replace("</robot>", extra + "</robot>"))
    return path


def test_an_arm_whose_actuators_are_out_of_joint_order_runs_as_the_same_arm_in_order(tmp_path):
    """Each actuator is mapped to its joint: the loop on the reordered file equals the loop on the example."""
    example = Path(__file__).resolve().parents[2] / "examples" / "three_link_arm.urdf"
    # The continuous plant: the same arithmetic whatever the order (the discrete plant's iterative solver
    # converges to its tolerance from either order: 1e-5 rad apart here).
    short = ["duration=0.5", "steady_start=0.25", "controller=!Pd {kp: [400], kd: [40]}", "feedback=state",
             "sampling.period=0", "sampling.plant=continuous"]
    scenarios = [load_scenario("arm-output-feedback", [f"plant=!UrdfArm {{file: {path}}}", *short])
                 for path in (example, _reordered_arm(tmp_path, transmissions=False))]
    loops = [make_state_feedback_diagram(s) for s in scenarios]
    assert [any(s.get_name() == "actuator_order" for s in loop.diagram.GetSystems()) for loop in loops] == [False, True]
    runs = [simulate(loop) for loop in loops]
    assert all(r.status == "ok" for r in runs), [r.message for r in runs]
    np.testing.assert_allclose(runs[1].arrays["q"], runs[0].arrays["q"], rtol=0, atol=1e-9)


def test_a_plant_with_transmissions_out_of_order_gets_its_actuators_mapped(tmp_path):
    """Drake reads the transmissions as they are (actuator k on the k-th declared one): ``actuator_order``
    feeds each actuator its own joint's torque, and the accelerations equal the in-order plant's."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    from afofc_drake.diagrams.plant import actuator_order
    from afofc_drake.models.robots import weld_root

    def accelerations(path, tau):
        builder = DiagramBuilder()
        plant = builder.AddSystem(MultibodyPlant(0.0))
        text = Path(path).read_text().replace('type="prismatic"', 'type="fixed"')  # the finger: not a joint here
        (model,) = Parser(plant).AddModelsFromString(text, "urdf")
        weld_root(plant, model)
        if plant.num_actuators() == 0:
            for name in ("upper_arm_joint", "forearm_joint", "hand_joint"):
                plant.AddJointActuator(name, plant.GetJointByName(name))
        plant.Finalize()
        order = actuator_order(plant)
        source = builder.AddSystem(ConstantVectorSource(tau))
        if order is None:
            builder.Connect(source.get_output_port(), plant.get_actuation_input_port())
        else:
            gain = builder.AddSystem(MatrixGain(order))
            builder.Connect(source.get_output_port(), gain.get_input_port())
            builder.Connect(gain.get_output_port(), plant.get_actuation_input_port())
        diagram = builder.Build()
        context = diagram.CreateDefaultContext()
        plant.SetPositions(plant.GetMyMutableContextFromRoot(context), [0.3, -0.5, 0.8])
        return order, diagram.EvalTimeDerivatives(context).CopyToVector()[3:6]

    tau = np.array([5.0, -2.0, 0.5])  # velocity order: upper arm, forearm, hand
    order, mapped = accelerations(_reordered_arm(tmp_path, transmissions=True), tau)
    assert order is not None and not np.array_equal(order, np.eye(3)), "the file's actuators are out of order"
    _, in_order = accelerations(Path(__file__).resolve().parents[2] / "examples" / "three_link_arm.urdf", tau)
    np.testing.assert_allclose(mapped, in_order, rtol=1e-12)


def test_check_model_draws_torques_within_each_joints_effort_limit(tmp_path):
    """A correct file with a joint limited below 10 N m passes (Drake clips beyond the limit, Pinocchio does
    not); the three-link example's hand is limited to 20 N m, here to 8."""
    from afofc_drake.models import UrdfArm, load_urdf_arm
    from afofc_drake.models.crosscheck import check_model

    text = (Path(__file__).resolve().parents[2] / "examples" / "three_link_arm.urdf").read_text()
    path = tmp_path / "weak_wrist.urdf"
    path.write_text(text.replace('effort="20"', 'effort="8"'))
    report = check_model(load_urdf_arm(UrdfArm(file=str(path))), samples=30)
    assert report.ok, report.table()


# The arms researchers bring, as files of example-robot-data (the docs' arms table).
ARMS_RESEARCHERS_USE = {"panda": "panda_description/urdf/panda.urdf", "xarm7": "xarm_description/urdf/xarm7.urdf",
                        "z1": "z1_description/urdf/z1.urdf", "so100": "so_arm_description/urdf/so100.urdf"}


def _effort_limited_run(override: list[str], preset: str = "arm-output-feedback"):
    from afofc_drake.models.plant_config import plant_effort_limits

    scenario = load_scenario(preset, override)
    run = simulate(scenario)
    limits = plant_effort_limits(scenario.plant)
    peak = np.max(np.abs(run.arrays["tau_applied"]), axis=0)
    assert np.all(peak <= limits * (1 + 1e-12)), f"{override}: peak |tau| {peak} above the effort limits {limits}"
    return run


ARMS_TABLE = {**{name: f"!UrdfArm {{file: {path}}}" for name, path in ARMS_RESEARCHERS_USE.items()},
              "ur3": "!LibraryRobot {name: ur3}", "ur5": "!LibraryRobot {name: ur5}",
              "ur10": "!LibraryRobot {name: ur10}", "three-link": "!UrdfArm {file: examples/three_link_arm.urdf}"}


@pytest.mark.slow
@pytest.mark.parametrize("name", list(ARMS_TABLE))
def test_the_generic_preset_tracks_each_arm_smoothly_out_of_the_box_within_its_effort_limits(name):
    """Issue 33's targets, with only the plant set: every joint's steady RMS error <= 0.01 rad, at most 5 % of every
    joint's torque power above 20 Hz, over the steady window and over the whole run, start included, and the torque
    the plant receives never above the file's effort limit."""
    run = _effort_limited_run([f"plant={ARMS_TABLE[name]}"])
    worst = max(run.metrics.steady_rms_error)
    assert run.status == "ok" and worst <= 0.01, f"{name}: {run.status}, worst {worst:.4g} rad"
    smoothness = run.metrics.smoothness
    assert max(smoothness.chatter_share) <= 0.05 and max(smoothness.run_chatter_share) <= 0.05, (name, smoothness)


def test_the_mass_matrix_scale_of_a_multi_sine_reads_the_arm_at_its_centre_and_covers_the_panda_path_load():
    """Sines start at the edge of their range (offset + sum_k A_k); the scale reads M at the offset, the middle
    (K recomputed with Pinocchio's CRBA there). Read at the start, the Panda's joint 2 budget, effort / K_22, was 77
    against the 74 that u_2 = (K^-1 tau)_j needs along the path (tau by Pinocchio's RNEA, plus the file's damping):
    the arm fell. At the centre the budget covers that load with margin."""
    import pinocchio as pin

    from afofc_drake.diagrams.references.sines import sines_value
    from afofc_drake.models import load_urdf_arm

    panda = "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}"
    scenario = load_scenario("arm-sines-output-feedback", [
        panda, "sampling.period=0", "sampling.plant=continuous", "actuation.limit=none",
        "controller.joint_scale.posture=centre"])  # the scale read once, at the centre
    offset = np.asarray(scenario.reference.offset)
    assert np.abs(np.asarray(scenario.home) - offset).max() > 0.18  # the start is the range's edge
    loop = make_state_feedback_diagram(dataclasses.replace(scenario, feedback="state"))
    law = loop.subsystem("controller_law")
    K = law.scale
    arm = load_urdf_arm(scenario.plant)
    order = arm.pin_to_drake_v
    model, data = arm.pin_model, arm.pin_model.createData()
    damping = np.full(7, 0.003)  # [N m s/rad] the file's, as Drake reads it

    def drake_order(matrix_or_vector):
        out = np.empty_like(matrix_or_vector)
        if matrix_or_vector.ndim == 2:
            out[np.ix_(order, order)] = matrix_or_vector
        else:
            out[order] = matrix_or_vector
        return out

    M_pin = pin.crba(model, data, offset[order])
    M = drake_order(np.triu(M_pin) + np.triu(M_pin, 1).T)
    w = scenario.controller.joint_scale.damping_frequency
    np.testing.assert_allclose(K, (M + np.diag(damping) / w) / 2.62, rtol=1e-9, atol=1e-12)
    times = np.arange(0.0, 4.0, 0.01)  # one period of the harmonics
    q, v, a = sines_value(scenario.reference, times)
    tau = np.array([drake_order(pin.rnea(model, data, qi[order], vi[order], ai[order])) + damping * vi
                    for qi, vi, ai in zip(q, v, a, strict=True)])
    load = np.abs(tau @ np.linalg.inv(K).T).max(axis=0)
    context = loop.diagram.CreateDefaultContext()
    loop.subsystem("fuzzy_controller").GetMyMutableContextFromRoot(context).SetContinuousState(
        np.full(25 * 7, 1e6))
    plant = loop.subsystem("plant")  # Theta far outside its box: tau = K S, S the budget
    tau = plant.get_actuation_input_port().Eval(plant.GetMyContextFromRoot(context))
    budget = np.linalg.solve(K, tau)
    np.testing.assert_allclose(budget, law.limit, rtol=1e-9)
    assert np.all(budget >= 1.3 * load), (budget, load)


@pytest.mark.slow
@pytest.mark.parametrize("offset", [[], [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]], ids=["searched", "ready"])
def test_the_multi_sine_preset_holds_the_panda_within_the_frankas_torque_rate(offset):
    """Issue 33's smooth-task target: the Panda on the multi-sine, at its searched home (where it fell while the
    scale read the sines' start) and at its ready posture, every joint's largest torque rate <= 1000 N m/s (measured
    486 and 341 N m/s), steady RMS <= 0.005 rad, every joint <= 5 % above 20 Hz, within the effort limits."""
    panda = "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}"
    run = _effort_limited_run([panda, f"reference.offset={offset}"], preset="arm-sines-output-feedback")
    smooth = run.metrics.smoothness
    assert run.status == "ok" and max(run.metrics.steady_rms_error) <= 0.005, run.metrics.steady_rms_error
    assert max(smooth.max_torque_rate) <= 1000.0 and max(smooth.chatter_share) <= 0.05, smooth
