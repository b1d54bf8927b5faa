"""Any task in every command: `afofc run` with a reference of each kind through --set or a scenario file, a task's
file travelling with its run folder, a task as a compare condition and a tune's base, the studies' per-period
checks on the task's period, and bad tasks refused before anything runs."""

import shutil

import numpy as np
import pytest

from afofc_drake.cli import main
from afofc_drake.diagrams.references import JointTrajectory, Sines, TaskSpace
from afofc_drake.results import load_result
from afofc_drake.results.files import FRAME_FIGURE, REFERENCE_FILE
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate
from afofc_drake.studies.compare import compare_cases, load_compare_spec
from afofc_drake.studies.tune import tune_spec_from_text
from afofc_drake.validation import InputError

SINES = "reference=!Sines {components: [{amplitude: [0.1], frequency: 0.5}, {amplitude: [0.05], frequency: 1.0}]}"
SHORT = ["--set", "duration=2", "--set", "steady_start=1"]


def _two_joint_csv(path):
    t = np.arange(0.0, 2.01, 0.02)
    q = 0.2 * np.sin(np.pi * t)[:, None] * np.array([1.0, -0.5]) * np.sin(np.pi * t / 2)[:, None]
    path.write_text("t,q1,q2\n" + "\n".join(f"{a:g},{b:.6f},{c:.6f}" for a, (b, c) in zip(t, q)) + "\n")
    return path


def test_afofc_run_takes_sines_through_set_and_tracks_them(tmp_path):
    out = tmp_path / "sines"
    assert main(["run", "tuned-output-feedback", "--out", str(out), "--set", SINES, *SHORT]) == 0
    result = load_result(out)
    assert isinstance(result.scenario.reference, Sines)
    np.testing.assert_allclose(result.arrays["q"][0], [0.15, 0.15], atol=1e-12)  # at rest at q_d(0)
    np.testing.assert_allclose(result.arrays["v"][0], 0, atol=1e-12)
    assert max(result.metrics.steady_rms_error) < 0.05


def test_a_trajectory_file_travels_with_its_run_folder(tmp_path, monkeypatch):
    csv = _two_joint_csv(tmp_path / "traj.csv")
    out = tmp_path / "run"
    assert main(["run", "tuned-output-feedback", "--out", str(out), "--set",
                 f"reference=!JointTrajectory {{file: {csv}}}", *SHORT]) == 0
    assert (out / REFERENCE_FILE).read_text() == csv.read_text()
    assert f"file: {REFERENCE_FILE}" in (out / "scenario.yaml").read_text()
    csv.unlink()  # the original is gone; the folder, moved, still reads and runs again
    moved = tmp_path / "elsewhere" / "run"
    shutil.move(out, moved)
    reloaded = load_result(moved)
    assert isinstance(reloaded.scenario.reference, JointTrajectory)
    monkeypatch.chdir(tmp_path)
    again = tmp_path / "again"
    assert main(["run", str(moved / "scenario.yaml"), "--out", str(again)]) == 0
    np.testing.assert_array_equal(load_result(again).arrays["q"], reloaded.arrays["q"])  # the same run


def test_waypoints_from_a_scenario_file_start_at_rest_at_the_first_knot(tmp_path):
    path = tmp_path / "task.yaml"
    path.write_text("duration: 3.0\nsteady_start: 2.0\nreference: !Waypoints {q: [[0.1, -0.1], [0.4, 0.2], "
                    "[0.1, -0.1]], t: [0, 1, 2], shape: minimum_jerk}\n")
    scenario = load_scenario(str(path))
    np.testing.assert_allclose(scenario.home, [0.1, -0.1])
    assert scenario.reference_period == 2.0  # the task's duration: the studies report once per task
    result = simulate(scenario)
    assert result.status == "ok"
    np.testing.assert_allclose(result.arrays["q_desired"][-1], [0.1, -0.1], atol=1e-12)  # held at the last knot


def test_a_task_is_a_compare_condition_and_a_tune_base():
    spec = load_compare_spec(text=f"""
base: tuned-output-feedback
set: [duration=2, steady_start=1]
controllers: {{fuzzy: [], pd: ["controller=!Pd {{kp: [200.0, 100.0], kd: [20.0, 10.0]}}"]}}
conditions: {{nominal: [], sines: ["{SINES}"]}}
""")
    cases, na = compare_cases(load_scenario("tuned-output-feedback"), spec)
    assert not na and len(cases) == 4
    assert {type(c.scenario.reference).__name__ for c in cases} == {"SquareWave", "Sines"}
    tune = tune_spec_from_text(f"""
base: tuned-output-feedback
set: ["{SINES}", duration=2, steady_start=1]
space: {{controller.fuzzy.gamma: {{low: 1.0, high: 100.0, log: true}}}}
trials: 2
""")
    assert tune.set[0] == SINES


def test_a_bad_task_is_one_line_and_runs_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,q1,q2\n0,0,0\n1,0.1,0.1\n")
    out = tmp_path / "never"
    assert main(["run", "tuned-output-feedback", "--out", str(out), "--set",
                 f"reference=!JointTrajectory {{file: {bad}}}"]) == 2
    assert "no column 't'" in capsys.readouterr().err and not out.exists()
    with pytest.raises(InputError, match=r"reference.q\[1\] must have 2 entries"):
        load_scenario("tuned-output-feedback", ["reference=!Waypoints {q: [[0, 0], [0, 0, 0]], t: [0, 1]}"])


def test_a_task_space_run_reports_the_frames_error_and_draws_its_path(tmp_path):
    theta = np.linspace(0, np.pi / 2, 11)
    points = np.column_stack([0.4 + 0.05 * np.cos(theta), 0.05 * np.sin(theta), 0.5 + 0 * theta])
    task = (f"reference=!TaskSpace {{frame: panda_hand, points: {np.round(points, 6).tolist()}, "
            f"t: {np.linspace(0, 1.5, 11).round(6).tolist()}, orientation: hold, "
            "posture: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]}")
    out = tmp_path / "circle"
    assert main(["run", "arm-output-feedback", "--out", str(out), "--set",
                 "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}", "--set", task, *SHORT]) == 0
    result = load_result(out)
    assert isinstance(result.scenario.reference, TaskSpace)
    m = result.to_dict()
    assert m["ik_residual_max"] < 1e-5 and len(m["ik_residual"]) == 11
    # the frame error is the distance between FK of q and the target: recomputed from the logged arrays
    error = np.linalg.norm(result.arrays["frame_position"] - result.arrays["frame_target"], axis=1)
    steady = error[result.arrays["t"] >= 1.0]
    assert m["frame_error_steady_max"] == pytest.approx(steady.max(), rel=1e-12)
    np.testing.assert_allclose(result.arrays["frame_target"][-1], points[-1], atol=1e-9)  # at rest at the end
    assert m["frame_error_steady_rms"] < 0.01
    assert (out / FRAME_FIGURE).stat().st_size > 10_000 and FRAME_FIGURE in (out / "report.html").read_text()


def test_the_waypoints_check_names_a_velocity_beyond_the_limit():
    with pytest.raises(InputError, match=r"q_d' of joint 1 reaches .* beyond its velocity limit 3.15 rad/s"):
        load_scenario("arm-output-feedback", ["plant=!LibraryRobot {name: ur5}", FAST])


FAST = "reference=!Waypoints {q: [[0, -1.5, 1.5, 0, 0, 0], [3, -1.5, 1.5, 0, 0, 0]], t: [0, 1]}"  # 5.6 rad/s
