"""An outcome's JSON form (metrics.json) and its flat row, read back field for field."""

import json
import math

from afofc_drake.simulation import Metrics, Outcome, RunStatus
from afofc_drake.simulation.outcome import Smoothness, TaskSpaceMetrics, ThetaRange

# A run's metrics.json mapping as simulate writes it (its keys in their order), every section present.
WRITTEN = {
    "rms_error": [0.1, 0.2], "max_error": [0.3, 0.4], "steady_rms_error": [0.01, 0.02],
    "steady_max_error": [0.03, 0.04], "peak_torque": [50.0, 20.0], "peak_applied_torque": [49.0, 19.0],
    "theta_min": -1.5, "theta_max": 2.5, "theta_s_final": 0.25,
    "frame": "tool", "frame_error_rms": 0.002, "frame_error_steady_rms": 0.001, "frame_error_steady_max": 0.003,
    "ik_residual_max": 1e-9, "ik_residual": [1e-9, 0.0],
    "status": "ok", "message": "", "t_end": 16.0, "feedback": "output", "torque_bound": 60.0,
    "joint_torque_bound": [60.0, 60.0], "effort_limits": [math.inf, 80.0], "wall_time_s": 1.25,
    "real_time_factor": 12.8, "integrator": {"num_steps_taken": 1818},
    "time_at_bound": [0.0, 0.1], "warnings": ["joint 2 chatters"],
    "chatter_share": [0.01, 0.2], "max_torque_rate": [100.0, 900.0], "torque_tv_per_s": [10.0, 90.0],
    "torque_sample_period": 0.001, "chatter_cutoff": 20.0,
}


def test_the_json_form_reads_back_into_typed_fields_and_writes_the_same_mapping_in_the_same_order():
    outcome = Outcome.from_dict(WRITTEN)
    assert outcome.status is RunStatus.OK and outcome.ok and outcome.wall_time_s == 1.25
    m = outcome.metrics
    assert m.theta == ThetaRange(-1.5, 2.5, 0.25) and m.task_space.frame == "tool"
    assert m.smoothness == Smoothness([0.01, 0.2], [100.0, 900.0], [10.0, 90.0], 0.001, 20.0)
    assert m.steady_rms_error == [0.01, 0.02] and m.integrator == {"num_steps_taken": 1818} and not m.extra
    back = outcome.to_dict()
    assert list(back) == list(WRITTEN) and json.dumps(back) == json.dumps(WRITTEN)
    assert json.dumps(Outcome.from_dict(json.loads(json.dumps(back))).to_dict()) == json.dumps(WRITTEN)


def test_an_older_or_a_process_s_mapping_keeps_what_it_has_and_what_the_type_does_not_know():
    older = {"steady_rms_error": [0.5], "status": "timeout", "message": "at t = 3 s: over budget",
             "wall_time_s": 20.0, "timing": {"ticks": 3}, "fault": None}
    outcome = Outcome.from_dict(older)
    assert outcome.status is RunStatus.TIMEOUT and not outcome.ok and outcome.message.startswith("at t = 3")
    assert outcome.metrics.theta is None and outcome.metrics.smoothness is None and outcome.metrics.t_end is None
    assert outcome.metrics.extra == {"timing": {"ticks": 3}, "fault": None}
    assert outcome.to_dict() == older  # nothing added, nothing lost
    assert Outcome.from_dict({}).status is RunStatus.FAILED  # no status: no finished run


def test_a_row_flattens_the_per_joint_figures_and_pads_a_missing_joint_with_nan():
    row = Outcome.from_dict(WRITTEN).row(3)
    assert row["status"] == "ok" and row["steady_rms_error_q2"] == 0.02 and math.isnan(row["steady_rms_error_q3"])
    assert row["chatter_share_q2"] == 0.2 and row["theta_min"] == -1.5 and row["frame_error_steady_rms"] == 0.001
    assert math.isnan(row["task_wall_s"]) and "warnings" not in row
    failed = Outcome.failed("ValueError: boom").row(2)
    assert failed["status"] == "failed" and math.isnan(failed["steady_rms_error_q1"]) and "theta_min" not in failed


def test_the_metrics_name_each_joint_s_figure_and_the_worst():
    m = Metrics(steady_rms_error=[0.2, math.nan, 0.5], smoothness=Smoothness([0.1], [1.0], [2.0], 0.001, 20.0),
                task_space=TaskSpaceMetrics("f", 0.0, 0.0, 0.0, 0.0, []))
    assert m.worst() == 0.5 and m.worst("chatter_share") == 0.1 and math.isnan(m.worst("peak_torque"))
    assert m.joint("chatter_share", 2)[0] == 0.1 and math.isnan(m.joint("chatter_share", 2)[1])


def test_the_metrics_alone_round_trip_through_their_json_form():
    figures = {k: v for k, v in WRITTEN.items() if k not in ("status", "message", "wall_time_s")}
    metrics = Metrics.from_dict(figures)
    assert json.dumps(metrics.to_dict()) == json.dumps(figures)
    assert Metrics.from_dict({"chatter_share": [0.1]}).extra == {"chatter_share": [0.1]}  # half a section: as read
    assert Metrics.from_dict({"chatter_share": [0.1]}).worst("chatter_share") == 0.1
