"""A tune trial's record: Optuna's user attributes read back field for field, its row, and the verdict on a trial
from its conditions' outcomes."""

import json
import math

import pytest

from afofc_drake.simulation import Metrics, Outcome, RunStatus
from afofc_drake.simulation.outcome import Smoothness
from afofc_drake.studies.status import StudyStatus
from afofc_drake.studies.tune.record import TrialRecord, judge, pruned_record, trials_columns
from afofc_drake.studies.tune.spec import TuneConstraints, TuneSpec
from afofc_drake.validation import InputError


def test_a_record_writes_only_what_differs_from_its_defaults_and_reads_back_the_same():
    record = TrialRecord(status="infeasible", reason="applied torque 5 % over a joint's limit", steady_rms=[0.1, 0.2],
                         conditions={"nominal": 0.2, "noise": None}, constraint=0.05, chatter=math.nan)
    attrs = json.loads(json.dumps(record.to_dict()))  # as Optuna's journal stores it
    assert set(attrs) == {"status", "reason", "steady_rms", "conditions", "constraint"}
    back = TrialRecord.from_dict(attrs)
    assert json.dumps(back.to_dict()) == json.dumps(record.to_dict()) and not back.feasible and back.counted
    assert TrialRecord.from_dict({"base": True, "an_older_key": 1}).base  # a key it does not know is left alone


def test_a_record_s_row_names_each_joint_and_condition():
    row = TrialRecord(steady_rms=[0.1], conditions={"nominal": 0.3}).row(2)
    assert row["steady_rms_q1"] == 0.1 and math.isnan(row["steady_rms_q2"]) and row["objective[nominal]"] == 0.3
    names = [c.name for c in trials_columns(["controller.gains.KP"], ["nominal"], 2)]
    assert names == ["trial", "controller.gains.KP", "status", "reason", "pruned_at_period", "objective",
                     "objective[nominal]", "steady_rms_q1", "steady_rms_q2", "peak_torque_q1", "peak_torque_q2",
                     "chatter", "torque_rate", "wall_time_s"]  # trials.csv's columns, as committed files hold them


def _ran(rms, status=RunStatus.OK, peak=1.0, wall=2.0):
    return Outcome(None, status, "" if status == RunStatus.OK else "it broke",
                   Metrics(steady_rms_error=rms, peak_applied_torque=[peak, peak], effort_limits=[10.0, 10.0]),
                   task_wall_s=wall)


def test_the_verdict_reads_each_condition_s_outcome():
    spec = TuneSpec(conditions={"nominal": [], "noise": []})
    names = list(spec.conditions)
    record, value, constraints = judge({"nominal": _ran([0.1, 0.2]), "noise": _ran([0.3, 0.1], wall=3.0)},
                                       names, spec, 2)
    assert record.status == "ok" and value == 0.3 and record.conditions == {"nominal": 0.2, "noise": 0.3}
    assert record.wall_time_s == 5.0 and record.task_wall_s == 3.0 and constraints["torque"] < 0
    record, value, _ = judge({"nominal": _ran([0.1, 0.2], peak=20.0), "noise": _ran([0.3, 0.1])}, names, spec, 2)
    assert record.status == "infeasible" and record.constraint == 1.0 and "100 % over" in record.reason
    record, value, _ = judge({"nominal": _ran([0.1, 0.2]), "noise": _ran([0.3, 0.1], RunStatus.TIMEOUT)},
                             names, spec, 2)
    assert record.status == "infeasible" and "noise: timeout (it broke)" in record.reason and value == 0.3
    record, value, _ = judge({"nominal": _ran([math.nan] * 2, RunStatus.FAILED)}, ["nominal"], TuneSpec(), 2)
    assert record.status == "failed" and value is None and record.reason == "it broke"
    smooth = TuneSpec(constraints=TuneConstraints(chatter=0.05))
    record, _, constraints = judge({"nominal": _ran([0.1, 0.2])}, ["nominal"], smooth, 2)
    assert record.status == "infeasible" and constraints["chatter"] == 1.0  # not measured: infeasible


def test_a_run_window_judges_the_whole_run_start_included():
    """A start that chatters (whole run 20 %) behind a smooth steady window (1 %): feasible on the steady window,
    infeasible with ``window: run``, and the record's figures are the window's."""
    outcome = _ran([0.1, 0.2])
    outcome.metrics.smoothness = Smoothness(chatter_share=[0.01, 0.01], max_torque_rate=[900.0, 900.0],
                                            torque_tv_per_s=[1.0, 1.0], torque_sample_period=0.001,
                                            chatter_cutoff=20.0, run_chatter_share=[0.2, 0.01],
                                            run_torque_rate=[500.0, 1200.0], torque_rate_limit=[1000.0, 1000.0])
    steady = TuneSpec(constraints=TuneConstraints(chatter=0.05, torque_rate=1000.0))
    record, _, constraints = judge({"nominal": outcome}, ["nominal"], steady, 2)
    assert record.status == "ok" and record.chatter == 0.01 and record.torque_rate == 900.0
    run = TuneSpec(constraints=TuneConstraints(chatter=0.05, torque_rate=1000.0, window="run"))
    record, _, constraints = judge({"nominal": outcome}, ["nominal"], run, 2)
    assert record.status == "infeasible" and record.chatter == 0.2 and record.torque_rate == 1200.0
    assert constraints["chatter"] == pytest.approx(3.0) and constraints["torque_rate"] == pytest.approx(0.2)


def test_a_constraint_window_it_does_not_know_is_refused():
    with pytest.raises(InputError, match=r"^constraints\.window must be one of \('steady', 'run'\), got 'start'$"):
        TuneConstraints(chatter=0.05, window="start").validate()


def test_a_pruned_record_keeps_the_conditions_it_finished():
    record = pruned_record({"nominal": _ran([0.1, 0.2]), "noise": Outcome.failed("", StudyStatus.CANCELLED)},
                           "pruned after nominal", None, 2)
    assert record.status == "pruned" and record.conditions == {"nominal": 0.2} and record.wall_time_s == 2.0
