"""afofc tune: trials on a real LocalCluster, resumable after a kill, every spec key checked first."""

import csv
import dataclasses
import json
import pickle
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from study_process import signal_after_rows

from afofc_drake.cli import main
from afofc_drake.results.files import TUNE_BEST, TUNE_CSV
from afofc_drake.scenario import apply_overrides, check_scenario, load_scenario
from afofc_drake.studies.engine import run_task
from afofc_drake.studies.tune import (
    TrialRecord,
    check_spec,
    condition_names,
    dump_tune_spec,
    load_tune_spec,
    overrides_for,
    tune_spec_from_text,
)
from afofc_drake.studies.tune.record import judge
from afofc_drake.validation import InputError

SHORT = """
base: paper-output-feedback
set: ["duration=1", "steady_start=0.5"]
space:
  controller.fuzzy.gamma: {low: 1000.0, high: 1.0e5, log: true}
  controller.gains.Q: {low: 1.0, high: 30.0, entries: [0, 1]}
  controller.robust.eps0: {choices: [0.001, 0.002]}
trials: TRIALS
seed: 3
min_wall_budget: 60.0
"""


def _rows(folder):
    path = folder / TUNE_CSV
    return list(csv.DictReader(path.open())) if path.is_file() else []


@pytest.mark.slow
def test_a_killed_tune_keeps_its_trials_resumes_and_its_best_yaml_runs_to_the_same_metrics(tmp_path, capsys):
    spec = tmp_path / "spec.yaml"
    spec.write_text(SHORT.replace("TRIALS", "6"))
    out = tmp_path / "tune"
    # SIGKILL: the client and its worker, mid-tune
    signal_after_rows(["tune", str(spec), "--out", str(out), "--workers", "1"], out / TUNE_CSV, 2,
                      signal.SIGKILL).wait()
    before = _rows(out)
    assert 2 <= len(before) < 6, f"the kill should land mid-tune, found {len(before)} trials"
    assert main(["tune", str(spec), "--out", str(out), "--workers", "2"]) == 0
    after = _rows(out)
    assert len(after) == 6, [r["trial"] for r in after]
    for row in before:  # finished trials were kept as they were, not run again
        assert row in after
    params = [tuple(r[k] for k in ("controller.fuzzy.gamma", "controller.gains.Q", "controller.robust.eps0")) for r in after]
    assert len(set(params)) == 6, "a trial was repeated"
    best = min((r for r in after if r["status"] == "ok"), key=lambda r: float(r["objective"]))
    assert main(["run", str(out / TUNE_BEST), "--out", str(tmp_path / "best")]) == 0
    metrics = json.loads((tmp_path / "best" / "metrics.json").read_text())
    assert repr(max(metrics["steady_rms_error"])) == best["objective"]  # to the last digit written
    # A different spec into the same folder is refused; more trials resume the same study.
    spec.write_text(SHORT.replace("TRIALS", "6").replace("seed: 3", "seed: 4"))
    assert main(["tune", str(spec), "--out", str(out)]) == 2
    assert "holds another tune" in capsys.readouterr().err


@pytest.mark.parametrize("change,key", [
    (("controller.fuzzy.gamma: {low: 1000.0, high: 1.0e5, log: true}", "controller.fuzzy.gama: {low: 1.0, high: 2.0}"), "space.controller.fuzzy.gama"),
    (("controller.fuzzy.gamma: {low: 1000.0, high: 1.0e5, log: true}", "controller.fuzzy.gamma: {low: 5.0, high: 2.0}"), "space.controller.fuzzy.gamma"),
    (("controller.fuzzy.gamma: {low: 1000.0, high: 1.0e5, log: true}", "controller.fuzzy.gamma: {low: 0.0, high: 2.0, log: true}"),
     "space.controller.fuzzy.gamma: log needs low > 0"),
    (("seed: 3", "seed: 3\nsampler: grid"), "sampler must be one of"),
    (("controller.gains.Q: {low: 1.0, high: 30.0, entries: [0, 1]}", "controller.gains.Q: {low: 1.0, high: 30.0, entries: [7]}"),
     "space.controller.gains.Q.entries"),
    (("controller.robust.eps0: {choices: [0.001, 0.002]}", "controller.robust.eps0: {choices: [0.001, -1.0]}"), "space.controller.robust.eps0 = -1.0"),
])
def test_a_bad_spec_is_one_line_naming_the_key(change, key, no_diagram_build):
    text = SHORT.replace("TRIALS", "4").replace(*change)
    with pytest.raises(InputError) as caught:
        tune_spec_from_text(text)
    assert key in str(caught.value) and "\n" not in str(caught.value), caught.value


def test_an_empty_space_is_refused():
    with pytest.raises(InputError, match="space is empty"):
        tune_spec_from_text("base: paper-output-feedback\nspace: {}\n")


def test_the_base_is_the_first_trial_so_the_best_is_never_worse_than_the_start(tmp_path, capsys):
    """A space of hopeless gains: every searched trial is worse than the base, and best.yaml is the base itself."""
    spec = tmp_path / "spec.yaml"
    spec.write_text("""
base: tuned-nominal-output-feedback
set: ["duration=2", "steady_start=1"]
space:
  controller.fuzzy.gamma: {low: 1.0, high: 10.0, log: true}
trials: 3
seed: 0
""")
    out = tmp_path / "tune"
    assert main(["tune", str(spec), "--out", str(out), "--workers", "2"]) == 0
    rows = _rows(out)
    preset_gd = load_scenario("tuned-nominal-output-feedback").controller.fuzzy.gamma  # the base's own, not a draw
    assert rows[0]["trial"] == "0" and float(rows[0]["controller.fuzzy.gamma"]) == preset_gd
    base = float(rows[0]["objective"])
    assert all(float(r["objective"]) > base for r in rows[1:]), rows
    printed = capsys.readouterr().out
    assert f"best: trial 0, {base:.4g} rad; the base scenario (trial 0): {base:.4g} rad" in printed, printed
    assert main(["run", str(out / TUNE_BEST), "--out", str(tmp_path / "best")]) == 0
    metrics = json.loads((tmp_path / "best" / "metrics.json").read_text())
    assert repr(max(metrics["steady_rms_error"])) == rows[0]["objective"]
    # The study's journal opens from another process with Optuna's own storage (as optuna-dashboard opens it).
    read = ("import optuna; from optuna.storages import JournalStorage; from optuna.storages.journal import "
            "JournalFileBackend; s = optuna.load_study(study_name='afofc-tune', storage=JournalStorage("
            f"JournalFileBackend({str(out / 'study.journal')!r}))); print(sorted(t.number for t in s.trials))")
    found = subprocess.run([sys.executable, "-c", read], capture_output=True, text=True, check=True).stdout
    assert found.strip() == str(sorted(int(r["trial"]) for r in rows)), found
    # The report's table: the best trial first, numbers to three significant digits.
    page = (out / "report.html").read_text()
    table = page[page.index("<table>"):]
    first = table.split("<tr>")[2]
    assert first.startswith("<td>0</td>") and f"{base:.3g}" in first, first
    assert repr(base) not in table  # not the 16 digits of trials.csv


CONDITIONS = """
base: paper-output-feedback
set: ["duration=1", "steady_start=0.5"]
space:
  controller.fuzzy.gamma: {low: 1000.0, high: 1.0e5, log: true}
conditions:
  nominal: []
  encoder 4096 counts/rev: [encoder.counts_per_rev=4096]
  noise 1e-3 rad: [encoder.noise_std=0.001, encoder.seed=1]
trials: 2
seed: 0
"""


def test_a_tune_over_conditions_runs_each_as_a_task_and_aggregates_the_worst(tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text(CONDITIONS)
    out = tmp_path / "tune"
    assert main(["tune", str(spec), "--out", str(out), "--workers", "2"]) == 0
    rows = _rows(out)
    names = ["nominal", "encoder 4096 counts/rev", "noise 1e-3 rad"]
    assert len(rows) == 2 and all(f"objective[{n}]" in rows[0] for n in names), list(rows[0])
    for row in rows:
        if row["status"] == "ok":
            assert float(row["objective"]) == max(float(row[f"objective[{n}]"]) for n in names), row
    best = min((r for r in rows if r["status"] == "ok"), key=lambda r: float(r["objective"]))
    assert main(["run", str(out / TUNE_BEST), "--out", str(tmp_path / "best")]) == 0  # the nominal condition
    metrics = json.loads((tmp_path / "best" / "metrics.json").read_text())
    assert repr(max(metrics["steady_rms_error"])) == best["objective[nominal]"]


@pytest.mark.parametrize("change,message", [
    (("  nominal: []\n", "  nominal: [encoder.noise=1]\n"), r"conditions.nominal: 'encoder.noise=1' names no scenario"),
    (("trials: 2\n", "trials: 2\naggregate: median\n"), r"aggregate must be one of \('worst', 'mean'\)"),
])
def test_a_bad_condition_or_aggregate_is_one_line_naming_the_key(change, message):
    with pytest.raises(InputError, match=message):
        tune_spec_from_text(CONDITIONS.replace(*change))


def test_an_empty_condition_list_is_refused():
    text = CONDITIONS[: CONDITIONS.index("conditions:")] + "conditions: {}\ntrials: 2\n"
    with pytest.raises(InputError, match="conditions is empty"):
        tune_spec_from_text(text)


@pytest.mark.parametrize("text", [SHORT.replace("TRIALS", "2"), CONDITIONS], ids=["nominal alone", "conditions"])
def test_the_spec_a_tune_folder_keeps_loads_back_to_the_same_spec(text):
    """tune.yaml is the spec as run: with no conditions it must not hold the empty conditions the loader refuses."""
    spec = tune_spec_from_text(text)
    dumped = dump_tune_spec(spec)
    assert ("conditions:" in dumped) == bool(spec.conditions)
    assert tune_spec_from_text(dumped) == spec


PRUNED = """
base: paper-output-feedback
set: ["duration=4", "steady_start=3", "reference.period=1"]
space:
  controller.fuzzy.gamma: {low: 1.0, high: 1.0e5, log: true}
conditions:
  nominal: []
  noise: [encoder.noise_std=0.001, encoder.seed=1]
  encoder: [encoder.counts_per_rev=4096]
trials: 8
seed: 0
pruner: {kind: percentile, percentile: 40.0, warmup_trials: 2, bound: false}  # the mid-run reports alone
"""
CONDITION_NAMES = ["nominal", "noise", "encoder"]
PERIODS = 4  # reports a run makes at most, plus one: duration / reference.period


def _pruned_tune(tmp_path, text: str):
    """The 8-trial tune of ``text`` on 2 workers: (spec path, folder, rows, pruned rows, the study read back)."""
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    spec = tmp_path / "spec.yaml"
    spec.write_text(text)
    out = tmp_path / "tune"
    assert main(["tune", str(spec), "--out", str(out), "--workers", "2"]) == 0
    rows = _rows(out)
    pruned = [r for r in rows if r["status"] == "pruned"]
    assert len(rows) == 8 and pruned, [(r["trial"], r["status"]) for r in rows]
    storage = JournalStorage(JournalFileBackend(str(out / "study.journal")))
    return spec, out, rows, pruned, optuna.load_study(study_name="afofc-tune", storage=storage)


@pytest.mark.slow
def test_a_pruned_trial_stops_at_a_period_worse_than_the_completed_trials_there_and_a_resume_keeps_it(tmp_path):
    import numpy as np

    spec, out, rows, pruned, study = _pruned_tune(tmp_path, PRUNED)
    trials = {t.number: t for t in study.trials}
    for row in pruned:
        period = int(row["pruned_at_period"])
        assert 1 <= period <= 3 and f"period {period} of " in row["reason"] and row["objective"] == "", row
        condition = next(c for c in CONDITION_NAMES if f"period {period} of {c}:" in row["reason"])
        step = CONDITION_NAMES.index(condition) * PERIODS + period
        trial = trials[int(row["trial"])]
        value = trial.intermediate_values[step]
        # Independently: the completed trials that had finished when it was pruned, same condition and period.
        earlier = [t.intermediate_values[step] for t in study.trials if t.state.name == "COMPLETE"
                   and t.datetime_complete < trial.datetime_complete and step in t.intermediate_values]
        assert len(earlier) >= 2 and value > np.percentile(earlier, 40.0), (value, earlier)
    complete = [t for t in study.trials if t.state.name == "COMPLETE"]
    every = sorted(c * PERIODS + p for c in range(3) for p in (1, 2, 3))
    assert all(sorted(t.intermediate_values) == every for t in complete), "every finished run reports each period"
    # A resumed tune keeps the pruned rows, and runs nothing more.
    assert main(["tune", str(spec), "--out", str(out), "--workers", "1"]) == 0
    assert _rows(out) == rows


@pytest.mark.slow
def test_the_bound_stops_a_trial_only_where_it_cannot_end_below_the_percentile(tmp_path):
    import numpy as np

    from afofc_drake.scenario import apply_overrides
    from afofc_drake.simulation import simulate
    from afofc_drake.studies.tune import check_spec, condition_scenario, load_tune_spec, overrides_for

    # The bound alone, on runs of two periods (it needs no period's report, so a shorter run tests it as well).
    text = PRUNED.replace("bound: false}", "mid_run: false}").replace('"duration=4", "steady_start=3"',
                                                                    '"duration=2", "steady_start=1"')
    spec_path, _, rows, pruned, study = _pruned_tune(tmp_path, text)
    spec = load_tune_spec(spec_path)
    base = check_spec(spec)
    trials = {t.number: t for t in study.trials}
    for row in pruned:  # which of the two stops a trial first depends on the workers' timing
        finished = [float(row[f"objective[{c}]"]) for c in CONDITION_NAMES if row[f"objective[{c}]"]]
        assert row["pruned_at_period"] == "" and row["objective"] == "", row
        trial = trials[int(row["trial"])]
        against = [trials[k] for k in TrialRecord.of(trial).pruned_against]
        assert len(against) >= 2 and all(t.state.name == "COMPLETE" and t.datetime_complete < trial.datetime_complete
                                         for t in against), row
        threshold = np.percentile([t.value for t in against], 40.0)
        if row["reason"].startswith("pruned after"):  # its finished conditions: the worst of them is above
            assert 1 <= len(finished) < len(CONDITION_NAMES), row
            assert max(finished) > threshold, (finished, threshold)
            continue
        # Stopped while running: that condition, run to its end, ends above the bound it stated, and so above the
        # threshold: the bound predicted nothing.
        name, _, message = row["reason"].partition(": ")
        stated = float(message.split("at least ")[1].split(" rad")[0])
        scenario = condition_scenario(apply_overrides(base, overrides_for(base, spec, trial.params)), spec, name)
        final = max(simulate(scenario).metrics.steady_rms_error)
        assert final >= stated > threshold, (row["reason"], final, threshold)
    for row in rows:
        if row["status"] == "ok":
            assert float(row["objective"]) == max(float(row[f"objective[{c}]"]) for c in CONDITION_NAMES), row


@pytest.mark.parametrize("pruner,message", [
    ("{kind: hyperband}", r"pruner.kind must be one of \('none', 'median', 'percentile'\)"),
    ("{kind: percentile, percentile: 100.0}", r"pruner.percentile must be in \(0, 100\)"),
    ("{kind: median, warmup_trials: 0}", r"pruner.warmup_trials must be >= 1"),
    ("{kind: median, patience: 3}", r"pruner.*patience"),
    ("{kind: median, window: 0.0}", r"pruner.window is a share of the reference period, in \(0, 1\]"),
])
def test_a_bad_pruner_is_one_line_naming_the_key(pruner, message, no_diagram_build):
    text = PRUNED.replace("pruner: {kind: percentile, percentile: 40.0, warmup_trials: 2, bound: false}",
                          f"pruner: {pruner}")
    with pytest.raises(InputError, match=message) as caught:
        tune_spec_from_text(text)
    assert "\n" not in str(caught.value)


SMOOTH = """
base: tuned-output-feedback
set: ["duration=1", "steady_start=0.5", "reference.period=1", "controller.fuzzy.gamma=4.93e7",
      "controller.gains.Q=[117.0, 117.0, 1.0, 1.0]"]
space:
  controller.gains.Q: {choices: [117.0, 1.0], entries: [0, 1]}
constraints: {chatter: 0.05, torque_rate: 10000.0}
trials: 4
seed: 1
"""


def test_the_smoothness_constraints_make_a_chattering_trial_infeasible_and_the_best_a_smooth_one(tmp_path):
    """The base (the tuned preset's Gd and Q before the chatter study), Q's position weight 117, tracks better but
    chatters (about 90 % of joint 2's power above 20 Hz, 3e5 N m/s on one tick); the paper's weight 1 does not
    (under 1 %, about 6000 N m/s)."""
    spec = tmp_path / "spec.yaml"
    spec.write_text(SMOOTH)
    out = tmp_path / "tune"
    assert main(["tune", str(spec), "--out", str(out), "--workers", "2"]) == 0
    rows = _rows(out)
    base = rows[0]
    assert base["trial"] == "0" and base["status"] == "infeasible", base
    assert float(base["chatter"]) > 0.05 and float(base["torque_rate"]) > 1e4, base
    assert "chatter share" in base["reason"] and "torque rate" in base["reason"], base["reason"]
    for row in rows:  # feasible exactly where both figures keep their limits
        within = float(row["chatter"]) <= 0.05 and float(row["torque_rate"]) <= 1e4
        assert (row["status"] == "ok") == within, row
    smooth = [r for r in rows if r["status"] == "ok"]
    assert smooth and all(float(r["objective"]) > float(base["objective"]) for r in smooth), rows
    assert main(["run", str(out / TUNE_BEST), "--out", str(tmp_path / "best")]) == 0
    metrics = json.loads((tmp_path / "best" / "metrics.json").read_text())
    assert repr(max(metrics["steady_rms_error"])) == min((r["objective"] for r in smooth), key=float)
    assert max(metrics["chatter_share"]) <= 0.05


@pytest.mark.parametrize("constraints,message", [
    ("{chatter: 1.5}", "constraints.chatter must be a share in (0, 1]"),
    ("{chatter: 0.0}", "constraints.chatter"),
    ("{torque_rate: -1.0}", "constraints.torque_rate must be a rate > 0"),
    ("{jerk: 3.0}", "jerk"),
])
def test_a_bad_constraint_is_one_line_naming_the_field(constraints, message):
    text = SMOOTH.replace("{chatter: 0.05, torque_rate: 10000.0}", constraints)
    with pytest.raises(InputError) as caught:
        tune_spec_from_text(text)
    assert message in str(caught.value) and "\n" not in str(caught.value), caught.value


UR10 = Path(__file__).resolve().parents[2] / "specs" / "tune" / "ur10.yaml"
TRIAL = {"controller.fuzzy.gamma": 1.5e6, "controller.robust.gamma": 1.0e5, "observer.eps": 3.0e-3,
         "controller.robust.eps0": 1.0e-3, "controller.gains.Q": 40.0}  # a point inside the docs' UR10 space
RUN_IN_A_FRESH_PROCESS = ("import pickle, sys; from afofc_drake.studies.engine import run_task; "
                          "scenario = pickle.loads(open(sys.argv[1], 'rb').read()); "
                          "open(sys.argv[2], 'wb').write(pickle.dumps(run_task(scenario, None, False)))")
TIMINGS = ("wall_time_s", "task_wall_s", "real_time_factor")


def _figures(outcome, spec, num_joints: int) -> str:
    """Everything of a trial's outcome but its timings: its metrics and its trials.csv row, as text (NaN equal)."""
    record, value, constraints = judge({"nominal": outcome}, condition_names(spec), spec, num_joints)
    row = {k: v for k, v in record.row(num_joints).items() if k not in TIMINGS}
    metrics = {k: v for k, v in outcome.to_dict().items() if k not in TIMINGS}
    return json.dumps([metrics, row, value, constraints], sort_keys=True)


@pytest.mark.parametrize("fused", ["true", "false"])
def test_a_trial_gives_the_same_figures_in_a_warm_worker_as_in_a_fresh_process(fused, tmp_path):
    """A worker runs every trial of a tune in one process: what it keeps from one run to the next (the compiled
    kernels, Drake's and numba's set-up, the module state) must not reach a trial's numbers, nor may a run of another
    arm and form in between. The trial runs here twice around a UR5 run of the other form, and once in a fresh
    process: the same metrics and row to the last digit."""
    spec = load_tune_spec(UR10)
    spec = dataclasses.replace(spec, set=[*spec.set, f"controller.fused={fused}", "duration=1", "steady_start=0.5"])
    base = check_spec(spec)
    trial = check_scenario(apply_overrides(base, overrides_for(base, spec, TRIAL)))
    other = check_scenario(apply_overrides(base, ["plant=!LibraryRobot {name: ur5}",
                                                  f"controller.fused={'false' if fused == 'true' else 'true'}"]))
    first = run_task(trial, None, False)
    between = run_task(other, None, False)
    again = run_task(trial, None, False)
    (tmp_path / "trial.pickle").write_bytes(pickle.dumps(trial))
    subprocess.run([sys.executable, "-c", RUN_IN_A_FRESH_PROCESS, str(tmp_path / "trial.pickle"),
                    str(tmp_path / "outcome.pickle")], check=True)
    fresh = pickle.loads((tmp_path / "outcome.pickle").read_bytes())
    assert first.ok and between.ok and fresh.ok, (first.message, between.message, fresh.message)
    n = base.num_joints
    assert _figures(first, spec, n) == _figures(fresh, spec, n)
    assert _figures(again, spec, n) == _figures(fresh, spec, n)
    assert _figures(between, spec, n) != _figures(fresh, spec, n)  # the comparison can fail
