"""The reference's variants: each builder's outputs against its closed form or its spline, the start at rest,
the sampled forms, and the one-line checks before anything runs."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.references import (
    JointTrajectory,
    SineComponent,
    Sines,
    SquareWave,
    TaskSpace,
    Waypoints,
    add_reference,
    reference_centre,
    reference_envelope,
    reference_period,
    reference_start,
    task_space_solution,
    validate_reference,
)
from afofc_drake.diagrams.references.common import loop_plant
from afofc_drake.diagrams.references.sines import sines_value
from afofc_drake.diagrams.references.waypoints import waypoints_trajectory
from afofc_drake.models.inverse_kinematics import frame_positions
from afofc_drake.models.plant_config import LibraryRobot
from afofc_drake.models.urdf_arm import UrdfArm
from afofc_drake.scenario import apply_overrides, load_scenario
from afofc_drake.systems.law_with_state import set_held_values
from afofc_drake.validation import CheckContext, InputError


def _check(config, num_joints: int, plant=None) -> None:
    """The reference slot's check, as the scenario runs it for a ``num_joints`` arm (``plant``: its model)."""
    validate_reference(config, CheckContext(prefix="reference", num_joints=num_joints, plant=plant))


UR5 = LibraryRobot("ur5")
PANDA = UrdfArm(file="panda_description/urdf/panda.urdf")
READY = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
SINES = Sines(offset=[0.3, -1.0], components=[SineComponent([0.2, 0.1], 0.25, [np.pi / 2, -np.pi / 2]),
                                               SineComponent([0.05, 0.02], 0.7, [np.pi / 2, np.pi / 2])])


def _outputs(config, n, times, **kwargs):
    """(q_d, v_d, x_d, a_d) of the built reference at ``times``, each (T, size)."""
    builder = DiagramBuilder()
    ports = add_reference(config=config, builder=builder, num_joints=n, **kwargs)
    names = ("q_desired", "v_desired", "x_desired", "a_desired")
    for name in names:
        builder.ExportOutput(getattr(ports, name), name)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    set_held_values(diagram, ports.held_initial_values, context)
    out = {name: [] for name in names}
    for t in times:
        context.SetTime(t)
        for name in names:
            out[name].append(diagram.GetOutputPort(name).Eval(context).copy())
    return [np.array(out[name]) for name in names]


def test_sines_give_their_closed_form_and_its_derivatives():
    times = np.linspace(0, 6, 61)
    q, v, x, a = _outputs(SINES, 2, times)
    q_ref, v_ref, a_ref = sines_value(SINES, times)
    np.testing.assert_allclose(q, q_ref, atol=1e-12)
    np.testing.assert_allclose(v, v_ref, atol=1e-12)
    np.testing.assert_allclose(a, a_ref, atol=1e-12)
    np.testing.assert_allclose(x, np.hstack([q_ref, v_ref]), atol=1e-12)
    np.testing.assert_allclose(reference_start(SINES), [0.3 + 0.2 + 0.05, -1.0 - 0.1 + 0.02], atol=1e-12)
    np.testing.assert_allclose(v[0], 0, atol=1e-12)  # at rest at t = 0
    assert reference_period(SINES) == pytest.approx(4.0)
    # the envelope bounds what the closed form reaches
    env = reference_envelope(SINES)
    fine = sines_value(SINES, np.linspace(0, 40, 40001))
    assert np.all(fine[0] >= env.q_min - 1e-12) and np.all(fine[0] <= env.q_max + 1e-12)
    assert np.all(np.abs(fine[2]) <= env.peak_acceleration + 1e-12)


def test_sines_must_start_at_rest():
    moving = Sines(offset=[0.0], components=[SineComponent([0.1], 0.5, [0.0])])
    with pytest.raises(InputError, match=r"q_d'\(0\) = 0.3142 rad/s on joint 1.*pi/2"):
        _check(moving, 1)


def test_minimum_jerk_waypoints_rest_at_every_knot_and_pass_halfway_at_the_middle():
    config = Waypoints(q=[[0.0, 0.0], [0.4, -0.2], [0.1, 0.3]], t=[0.0, 2.0, 3.0])
    trajectory = waypoints_trajectory(config)
    for k, tk in enumerate(config.t):
        np.testing.assert_allclose(trajectory.value(tk)[:, 0], config.q[k], atol=1e-12)
        np.testing.assert_allclose(trajectory.EvalDerivative(tk, 1)[:, 0], 0, atol=1e-9)
        np.testing.assert_allclose(trajectory.EvalDerivative(tk, 2)[:, 0], 0, atol=1e-8)
    np.testing.assert_allclose(trajectory.value(1.0)[:, 0], [0.2, -0.1], atol=1e-12)
    # peak speed of a minimum-jerk move: 15/8 of its mean (joint 1's faster move: 0.3 rad in 1 s)
    assert reference_envelope(config).peak_velocity[0] == pytest.approx(15 / 8 * 0.3 / 1.0, rel=1e-3)
    q, v, _, a = _outputs(config, 2, [0.5, 5.0])
    np.testing.assert_allclose(q[1], [0.1, 0.3], atol=1e-12)  # held at rest after the last knot
    np.testing.assert_allclose(np.hstack([v[1], a[1]]), 0, atol=1e-12)
    assert reference_period(config) == 3.0


def test_cubic_waypoints_are_c2_and_rest_only_at_the_ends():
    config = Waypoints(q=[[0.0], [0.4], [0.1], [0.0]], t=[0.0, 1.0, 2.0, 3.5], shape="cubic")
    trajectory = waypoints_trajectory(config)
    for tk in config.t[1:-1]:  # second derivative continuous at the inner knots
        left, right = trajectory.EvalDerivative(tk - 1e-9, 2), trajectory.EvalDerivative(tk + 1e-9, 2)
        np.testing.assert_allclose(left, right, atol=1e-6)
    assert abs(trajectory.EvalDerivative(1.0, 1)[0, 0]) > 0.01
    np.testing.assert_allclose([trajectory.EvalDerivative(t, 1)[0, 0] for t in (0.0, 3.5)], 0, atol=1e-12)


def _csv(path, header, rows):
    path.write_text(",".join(header) + "\n" + "\n".join(",".join(f"{v:g}" for v in row) for row in rows) + "\n")
    return str(path)


def _ur5_rows(t):
    return [[tk, *(0.3 * np.sin(0.5 * tk) * np.ones(6) + np.arange(6) * 0.1)] for tk in t]


def test_a_joint_trajectory_file_is_splined_with_derivatives_consistent_with_its_positions(tmp_path):
    t = np.arange(0, 4.01, 0.05) + 10.0  # shifted to start at 0
    file = _csv(tmp_path / "traj.csv", ["t", *[f"q{j + 1}" for j in range(6)]], _ur5_rows(t))
    config = JointTrajectory(file=file)
    _check(config, 6, UR5)
    times = np.linspace(0.2, 3.8, 50)
    q, v, _, a = _outputs(config, 6, times, plant_config=UR5)
    step = 1e-5
    q_plus = _outputs(config, 6, times + step, plant_config=UR5)[0]
    q_minus = _outputs(config, 6, times - step, plant_config=UR5)[0]
    np.testing.assert_allclose((q_plus - q_minus) / (2 * step), v, atol=1e-6)
    np.testing.assert_allclose((q_plus - 2 * q + q_minus) / step**2, a, atol=2e-3)
    np.testing.assert_allclose(q[:, 0], 0.3 * np.sin(0.5 * (times + 10)), atol=1e-4)  # the file's own curve
    np.testing.assert_allclose(reference_start(config, UR5), [0.3 * np.sin(5.0) + 0.1 * j for j in range(6)],
                               atol=1e-5)
    assert reference_period(config, UR5) == pytest.approx(4.0)


def test_a_joint_trajectory_file_reads_the_arms_joint_names(tmp_path):
    names = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
             "wrist_3_joint"]
    rows = _ur5_rows(np.arange(0, 2.01, 0.1))
    file = _csv(tmp_path / "named.csv", ["t", *reversed(names)], [[r[0], *reversed(r[1:])] for r in rows])
    np.testing.assert_allclose(reference_start(JointTrajectory(file=file), UR5), rows[0][1:], atol=1e-12)


@pytest.mark.parametrize("header, rows, message", [
    (["time", "q1", "q2", "q3", "q4", "q5", "q6"], [[0] * 7, [1] * 7], r"no column 't'"),
    (["t", "q1", "q2", "q3", "q4", "q5", "q6"], [[0] * 7, [1] * 7, [1] * 7], r"column t must increase: entry 3"),
    (["t", "q1", "q2", "q3"], [[0] * 4, [1] * 4], r"the arm has 6 joints .* got 3 \(q1, q2, q3\)"),
    (["t", "q1", "q2", "q3", "q4", "q5", "q6"], [[0, 0, 0, 0, 0, 0, 0], [1, 0, 0, 4, 0, 0, 0]],
     r"knot 2 takes joint 3 to 4 rad, beyond its position limits \[-3.142, 3.142\]"),
    (["t", "q1", "q2", "q3", "q4", "q5", "q6"], [[0, 0, 0, 0, 0, 0, 0], [0.5, 3, 0, 0, 0, 0, 0]],
     r"q_d' of joint 1 reaches 9 rad/s, beyond its velocity limit 3.15 rad/s"),
])
def test_a_bad_trajectory_file_is_one_line_naming_it(tmp_path, header, rows, message):
    file = _csv(tmp_path / "bad.csv", header, rows)
    with pytest.raises(InputError, match=message):
        _check(JointTrajectory(file=file), 6, UR5)


def test_waypoints_beyond_a_limit_and_of_the_wrong_size_are_named():
    with pytest.raises(InputError, match=r"reference.q\[1\] must have 6 entries"):
        _check(Waypoints(q=[[0.0] * 6, [0.0] * 5], t=[0, 1]), 6, UR5)
    with pytest.raises(InputError, match=r"knot 2 takes joint 3 to 3.5 rad"):
        _check(Waypoints(q=[[0.0] * 6, [0, 0, 3.5, 0, 0, 0]], t=[0, 4]), 6, UR5)
    with pytest.raises(InputError, match=r"reference.t must increase: entry 3"):
        _check(Waypoints(q=[[0.0] * 6] * 3, t=[0, 1, 0.5]), 6, UR5)


def _circle(n=21, radius=0.1):
    theta = np.linspace(0, np.pi, n)
    return (np.array([0.4, 0.0, 0.5]) + radius * np.column_stack([np.cos(theta), np.sin(theta), 0 * theta])).tolist()


def test_a_task_space_path_is_solved_to_knots_that_place_the_frame_on_its_points():
    config = TaskSpace(frame="panda_hand", points=_circle(), t=np.linspace(0, 4, 21).tolist(), orientation="hold",
                       posture=READY)
    _check(config, 7, PANDA)
    solution = task_space_solution(config, PANDA)
    assert solution.residual.max() < 1e-5  # inverse_kinematics.POSITION_TOLERANCE
    reached = frame_positions(loop_plant(PANDA), "panda_hand", solution.q)
    np.testing.assert_allclose(reached, config.points, atol=1e-5)
    np.testing.assert_allclose(reference_start(config, PANDA), solution.q[0], atol=1e-12)
    assert np.max(np.abs(np.diff(solution.q, axis=0))) < 0.2  # seeded from the last knot: no jump between branches
    # the hand's orientation is held: its rotation at the last knot is the first knot's (to the solver's
    # feasibility on Drake's trace form of the angle bound, about 1e-3 rad)
    plant = loop_plant(PANDA)
    context = plant.CreateDefaultContext()
    rotations = []
    for q in solution.q[[0, -1]]:
        plant.SetPositions(context, q)
        rotations.append(plant.CalcRelativeRotationMatrix(context, plant.world_frame(),
                                                          plant.GetFrameByName("panda_hand")).matrix())
    np.testing.assert_allclose(rotations[0], rotations[1], atol=1e-3)


def test_a_task_space_frame_the_arm_lacks_and_a_point_out_of_reach_are_named():
    with pytest.raises(InputError, match=r"reference.frame: the arm has no frame 'hand'; its frames: .*panda_hand"):
        _check(TaskSpace(frame="hand", points=_circle(3), t=[0, 1, 2]), 7, PANDA)
    far = _circle(3)
    far[2] = [2.0, 0.0, 0.5]
    with pytest.raises(InputError, match=r"cannot reach point 3 \[2.0, 0.0, 0.5\] of panda_hand: 1\.\d+ m left"):
        _check(TaskSpace(frame="panda_hand", points=far, t=[0, 1, 2], posture=READY), 7, PANDA)


@pytest.mark.parametrize("discrete", [False, True])
def test_a_sampled_loop_reads_a_time_based_reference_at_its_ticks(discrete):
    h = 0.01
    times = np.array([0.0, 0.5, 1.23])
    exact = sines_value(SINES, times)
    q, v, x, a = _outputs(SINES, 2, times, sample_period=h, read_before_update=discrete)
    np.testing.assert_allclose(np.hstack([q, v]), np.hstack(exact[:2]), atol=1e-12)  # the loggers: at the time
    if discrete:  # before a discrete plant: the value at the tick, before the tick's updates
        np.testing.assert_allclose(np.hstack([x, a]), np.hstack(exact), atol=1e-12)
    else:  # the holds give the controller x_d(0), q_d''(0) until their first sample
        np.testing.assert_allclose(np.hstack([x, a]), np.tile(np.hstack([e[0] for e in exact]), (3, 1)), atol=1e-12)


def test_the_reference_loads_untagged_as_a_square_wave_and_tagged_through_set():
    scenario = load_scenario("paper-output-feedback")
    assert isinstance(scenario.reference, SquareWave)
    sines = apply_overrides(scenario, ["reference=!Sines {components: [{amplitude: [0.1], frequency: 0.5}]}"])
    assert isinstance(sines.reference, Sines) and sines.reference.components[0].amplitude == [0.1, 0.1]
    np.testing.assert_allclose(sines.home, [0.1, 0.1])  # the two-link arm's home is 0; a cosine starts at +A
    with pytest.raises(InputError, match=r"unknown tag !Sine\b.*did you mean !Sines"):
        load_scenario("paper-output-feedback", ["reference=!Sine {components: []}"])


def test_the_centre_is_a_square_waves_start_the_sines_offset_and_a_splines_start():
    square = SquareWave(period=8.0, amplitude=[0.5, 0.2], offset=[0.3, -1.0], wn=2.0)
    np.testing.assert_array_equal(reference_centre(square), reference_start(square))  # bit for bit: unchanged
    np.testing.assert_array_equal(reference_centre(SINES), [0.3, -1.0])
    np.testing.assert_allclose(reference_start(SINES), [0.3 + 0.2 + 0.05, -1.0 - 0.1 + 0.02], atol=1e-12)
    moves = Waypoints(q=[[0.0, 1.0], [1.0, -1.0], [0.5, 0.0]], t=[0.0, 2.0, 4.0], shape="minimum_jerk")
    np.testing.assert_array_equal(reference_centre(moves), reference_start(moves))  # a spline keeps its start
