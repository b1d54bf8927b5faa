"""Every example runs (short durations) and does what its docstring says."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_controller_of_your_own_fills_the_slot_and_tracks():
    metrics = _load("custom_controller").main(["--duration", "2"])
    assert metrics["status"] == "ok" and max(metrics["steady_rms_error"]) < 0.05, metrics["steady_rms_error"]


def test_an_arm_from_a_urdf_file_runs_within_its_effort_limits():
    metrics = _load("urdf_arm").main(["--duration", "2"])
    assert metrics["status"] == "ok", metrics["message"]
    assert len(metrics["steady_rms_error"]) == 3 and np.all(np.isfinite(metrics["steady_rms_error"]))
    assert np.all(np.array(metrics["peak_applied_torque"]) <= np.array(metrics["effort_limits"]) + 1e-9)


@pytest.mark.slow
def test_a_sweep_from_python_writes_its_rows(tmp_path):
    rows = _load("sweep_from_python").main(["--out", str(tmp_path / "sweep"), "--duration", "1", "--workers", "2"])
    assert sorted(r["observer.eps"] for r in rows) == ["0.005", "0.01", "0.02"]
    assert all(r["status"] == "ok" for r in rows), rows


def test_a_controller_of_your_own_on_the_error_port_runs_under_output_feedback():
    from afofc_drake.loop import make_closed_loop_diagram
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation import simulate

    factory = f"{Path(EXAMPLES / 'custom_controller.py')}:error_pd"
    controller = f"controller=!Python {{factory: '{factory}', params: {{kp: [4000], kd: [400]}}}}"
    scenario = load_scenario("paper-output-feedback", [controller, "observer.eps=0.002", "duration=2", "steady_start=1"])
    loop = make_closed_loop_diagram(scenario)
    assert loop.subsystem("observer") is not None and loop.subsystem("error_pd") is not None  # it reads e_hat
    result = simulate(loop)
    assert result.status == "ok" and max(result.metrics.steady_rms_error) < 0.005, result.metrics


def test_the_panda_hand_draws_its_circle_through_inverse_kinematics():
    metrics = _load("task_space").main(["--duration", "2"])
    assert metrics["status"] == "ok", metrics["message"]
    assert metrics["ik_residual_max"] < 1e-5 and len(metrics["ik_residual"]) == 161
    assert metrics["frame_error_steady_rms"] < 0.005, metrics["frame_error_steady_rms"]


def test_the_ur5_follows_its_trajectory_file():
    metrics = _load("joint_trajectory").main(["--duration", "2"])
    assert metrics["status"] == "ok", metrics["message"]
    assert len(metrics["steady_rms_error"]) == 6 and max(metrics["steady_rms_error"]) < 0.01
