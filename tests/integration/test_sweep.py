"""The sweep engine on a real dask LocalCluster: failures are rows, a killed sweep resumes without
losing or duplicating a row, and a sweep's rows equal single runs. Plus failing runs in `afofc run`."""

import json
import pickle
import signal
import time
from pathlib import Path

import numpy as np
import pytest
from study_process import signal_after_rows

from afofc_drake.cli import main
from afofc_drake.results import load_result
from afofc_drake.results.files import SWEEP_CSV, SWEEP_SPEC
from afofc_drake.scenario import apply_overrides, dump_scenario, load_scenario
from afofc_drake.simulation import simulate
from afofc_drake.studies.engine import close_client, make_client
from afofc_drake.studies.sweep import expand, read_rows, run_sweep, sweep_spec_from_text
from afofc_drake.validation import InputError

# eps = 1e-4 with fixed 1 ms steps and the tuned gains diverges within 0.1 s (the observer's poles at
# 1e4 rad/s are far outside RK3's stability region at that step); eps = 0.0025 runs.
DIVERGING_SPEC = """
base: tuned-nominal-output-feedback
set: [duration=1, steady_start=0.5, simulator.use_error_control=false, simulator.max_step_size=0.001]
grid:
  observer.eps: [0.0025, 1.0e-4]
  controller.fuzzy.gamma: [3.0e6, 1.0e6]
"""


@pytest.fixture(scope="module")
def client():
    dask_client = make_client(workers=2)
    yield dask_client
    close_client(dask_client)


def test_spec_expands_to_a_seeded_grid_times_draws_and_names_a_bad_run():
    spec = sweep_spec_from_text("""
base: paper-state-feedback
set: ["duration=2", "steady_start=1"]
grid: {controller.fuzzy.gamma: [3000, 30000], feedback: [state, output]}
random: {samples: 3, seed: 7, fields: {plant.m2: {uniform: [2.8, 5.2]}, encoder.seed: {integers: [0, 1000]}}}
""")
    cases = expand(spec)
    assert len(cases) == 2 * 2 * 3
    assert [c.run for c in cases] == [f"run-{i:04d}" for i in range(12)]
    assert {c.scenario.feedback for c in cases} == {"state", "output"}
    masses = [c.scenario.plant.m2 for c in cases[:3]]
    assert all(2.8 <= m <= 5.2 for m in masses) and len(set(masses)) == 3
    assert [c.scenario.plant.m2 for c in expand(spec)[:3]] == masses  # seeded: the same draw every time
    assert cases[4].scenario.controller.fuzzy.gamma == 3000.0 and cases[4].scenario.feedback == "output"
    bad = sweep_spec_from_text("base: paper-state-feedback\ngrid: {observer.eps: [0.01, -1]}\n")
    with pytest.raises(InputError, match=r"run-0001 \(observer.eps=-1\): observer.eps must be > 0"):
        expand(bad)
    with pytest.raises(InputError, match="exactly one of uniform"):
        expand(sweep_spec_from_text("random: {samples: 2, fields: {plant.m2: {}}}\n"))


def test_a_run_result_pickles_through_its_scenario_yaml():
    run = simulate(load_scenario("paper-state-feedback", ["duration=0.2", "steady_start=0.1"]))
    back = pickle.loads(pickle.dumps(run))
    assert dump_scenario(back.scenario) == dump_scenario(run.scenario)
    np.testing.assert_array_equal(back.arrays["q"], run.arrays["q"])


@pytest.mark.slow
def test_diverging_run_is_a_failed_row_and_rows_equal_single_runs(client, tmp_path):
    spec = sweep_spec_from_text(DIVERGING_SPEC)
    summary = run_sweep(spec, tmp_path / "sweep", client=client, progress=False)
    rows = {r["run"]: r for r in read_rows(tmp_path / "sweep" / SWEEP_CSV)}
    assert sorted(rows) == ["run-0000", "run-0001", "run-0002", "run-0003"]
    statuses = {run: (r["observer.eps"], r["status"]) for run, r in rows.items()}
    assert all(status == ("ok" if eps == "0.0025" else "failed") for eps, status in statuses.values()), statuses
    failed = [r for r in rows.values() if r["status"] == "failed"]
    assert all("diverged at t = " in r["message"] or "NaN" in r["message"] for r in failed), failed
    assert summary.counts == {"ok": 2, "failed": 2}
    # every ok row equals the same scenario run on its own, to the last digit written
    for case in expand(spec):
        row = rows[case.run]
        if row["status"] != "ok":
            continue
        single = simulate(case.scenario).to_dict()
        for j in range(2):
            assert float(row[f"steady_rms_q{j + 1}"]) == single["steady_rms_error"][j]
            assert float(row[f"max_error_q{j + 1}"]) == single["max_error"][j]
            assert float(row[f"peak_torque_q{j + 1}"]) == single["peak_torque"][j]
    assert (tmp_path / "sweep" / "summary.png").stat().st_size > 5000
    page = (tmp_path / "sweep" / "report.html").read_text()
    assert all(run in page for run in rows) and "summary.png" in page and "failed" in page
    assert "spec hash" in (tmp_path / "sweep" / SWEEP_SPEC).read_text().splitlines()[0]


@pytest.mark.slow
def test_killed_sweep_keeps_its_rows_and_resumes_only_what_is_missing(tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text("base: paper-state-feedback\nset: [duration=8, steady_start=4]\n"
                    "grid: {controller.fuzzy.gamma: [1000, 2000, 3000, 4000, 5000, 6000]}\n")
    out = tmp_path / "sweep"
    # SIGKILL: the client and its worker processes, mid-sweep
    signal_after_rows(["sweep", str(spec), "--out", str(out), "--workers", "1"], out / SWEEP_CSV, 1, signal.SIGKILL,
                      timeout=120).wait()
    before = {r["run"]: r for r in read_rows(out / SWEEP_CSV)}
    assert 1 <= len(before) < 6, f"the kill should land mid-sweep, found {len(before)} rows"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "2"]) == 0
    after = read_rows(out / SWEEP_CSV)
    runs = [r["run"] for r in after]
    assert sorted(runs) == [f"run-{i:04d}" for i in range(6)], runs  # every run once, none twice
    for run, row in before.items():  # rows of the killed call were kept, not run again
        assert next(r for r in after if r["run"] == run) == row
    assert all(r["status"] == "ok" for r in after)
    assert main(["sweep", str(spec), "--out", str(out)]) == 0  # nothing missing: nothing runs
    assert read_rows(out / SWEEP_CSV) == after


def test_a_folder_of_another_sweep_is_refused(tmp_path):
    (tmp_path / SWEEP_SPEC).write_text("# spec hash 0000000000000000\nbase: paper-state-feedback\n")
    spec = sweep_spec_from_text("base: paper-state-feedback\nset: [duration=1, steady_start=0.5]\n")
    with pytest.raises(InputError, match="holds another sweep"):
        run_sweep(spec, tmp_path, progress=False)


@pytest.mark.slow
def test_cli_run_that_diverges_exits_1_with_one_line_and_a_partial_log(tmp_path, capsys):
    args = ["run", "tuned-nominal-output-feedback", "--out", str(tmp_path / "bad")]
    for item in ("observer.eps=1e-4", "duration=1", "steady_start=0.5", "simulator.use_error_control=false",
                 "simulator.max_step_size=0.001"):
        args += ["--set", item]
    assert main(args) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "t = " in err[0] and "observer.eps" in err[0] and "Traceback" not in err[0], err
    metrics = json.loads((tmp_path / "bad" / "metrics.json").read_text())
    assert metrics["status"] == "failed" and metrics["t_end"] < 1.0
    partial = load_result(tmp_path / "bad")
    assert 0 < partial.arrays["t"].size < 100  # logged up to the failure, not the whole second


def test_cli_run_past_its_wall_budget_is_a_timeout(tmp_path):
    scenario = apply_overrides(load_scenario("tuned-output-feedback"), ["duration=16"])
    run = simulate(scenario, wall_budget=0.3)
    assert run.status == "timeout" and run.metrics.t_end < 16.0
    assert "wall-clock budget" in run.message


def test_a_python_controller_runs_in_a_sweep_on_every_worker(client, tmp_path):
    """The example's factory, named by its file, on a 2-worker LocalCluster: every worker imports it (the engine
    ships the file), and each row equals the same run in this process."""
    example = Path(__file__).resolve().parents[2] / "examples" / "custom_controller.py"
    spec = sweep_spec_from_text(f"""
base: paper-state-feedback
set: ["duration=1", "steady_start=0.5", "controller=!Python {{factory: '{example}:my_pd', params: {{kp: [4000], kd: [400]}}}}"]
grid: {{controller.params.kp: ["[2000]", "[4000]", "[8000]"]}}
""")
    summary = run_sweep(spec, tmp_path / "sweep", client=client, progress=False)
    assert summary.counts == {"ok": 3}, summary.counts
    rows = {r["controller.params.kp"]: r for r in read_rows(tmp_path / "sweep" / SWEEP_CSV)}
    assert len(rows) == 3
    errors = [float(rows[kp]["steady_rms_q1"]) for kp in ("[2000]", "[4000]", "[8000]")]
    assert errors[0] > errors[1] > errors[2], errors  # a stiffer PD tracks closer
    here = simulate(load_scenario("paper-state-feedback", [*spec.set[:2], spec.set[2], "controller.params.kp=[4000]"]))
    assert float(rows["[4000]"]["steady_rms_q1"]) == here.metrics.steady_rms_error[0]


def test_a_python_factory_that_fails_is_one_line_before_any_run(tmp_path):
    bad = tmp_path / "bad_factory.py"
    bad.write_text("def make(kp):\n    return 42\n")
    for controller, message in [
        (f"!Python {{factory: '{bad}:make', params: {{kp: 1.0}}}}", "returned int, not a builder"),
        (f"!Python {{factory: '{bad}:make', params: {{kd: 1.0}}}}", "controller.params: .*unexpected keyword"),
        (f"!Python {{factory: '{bad}:missing'}}", "has no function 'missing'"),
        ("!Python {factory: 'no_such_package.mod:make'}", "cannot import 'no_such_package.mod'"),
        ("!Python {factory: 'make'}", "must look like package.module:function"),
    ]:
        spec = sweep_spec_from_text(f"base: paper-state-feedback\nset: [\"controller={controller}\"]\n")
        with pytest.raises(InputError, match=message):
            expand(spec)


@pytest.mark.slow
@pytest.mark.parametrize("sig, said, code", [(signal.SIGINT, "interrupted", 130),
                                             (signal.SIGTERM, "terminated (SIGTERM)", 143)])
def test_ctrl_c_or_sigterm_stops_a_study_within_seconds_with_one_line_and_it_resumes(tmp_path, sig, said, code):
    spec = tmp_path / "spec.yaml"
    spec.write_text("base: paper-state-feedback\nset: [duration=3, steady_start=1.5]\n"
                    "grid: {observer.eps: [0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08]}\n")
    out = tmp_path / "sweep"
    # The signal to the whole process group, as a terminal's Ctrl-C or a batch system's kill
    process = signal_after_rows(["sweep", str(spec), "--out", str(out), "--workers", "2"], out / SWEEP_CSV, 2,
                                sig, timeout=120, capture=True)
    interrupted = time.monotonic()
    _, err = process.communicate(timeout=30)
    assert time.monotonic() - interrupted < 10 and process.returncode == code, (process.returncode, err[-500:])
    assert err.strip().splitlines()[-1] == (f"afofc: {said}; every finished row is kept in {out}/: the same "
                                            "command resumes")
    if sig == signal.SIGTERM:  # (Ctrl-C also reaches the workers, whose own handlers print their tracebacks)
        assert "leaked semaphore" not in err and "Traceback" not in err, err[-1000:]
    kept = read_rows(out / SWEEP_CSV)
    assert 2 <= len(kept) < 8
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "2"]) == 0
    assert len(read_rows(out / SWEEP_CSV)) == 8


def test_check_lists_every_run_and_runs_nothing(tmp_path, capsys):
    spec = tmp_path / "spec.yaml"
    spec.write_text("base: paper-state-feedback\nset: [duration=1, steady_start=0.5]\n"
                    "grid: {observer.eps: [0.01, 0.02]}\nrandom: {samples: 2, seed: 0, fields: "
                    "{plant.m2: {uniform: [3.0, 5.0]}}}\n")
    out = tmp_path / "sweep"
    assert main(["sweep", str(spec), "--out", str(out), "--check"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(f"--check: everything loads and checks; would run 4 runs into {out}/")
    assert [line.split()[0] for line in lines[1:5]] == ["run-0000", "run-0001", "run-0002", "run-0003"], lines
    assert "observer.eps=0.01, plant.m2=" in lines[1] and lines[-1] == "(nothing ran)" and not out.exists()
    spec.write_text("base: paper-state-feedback\ngrid: {observer.eps: [0.01, -1]}\n")
    assert main(["sweep", str(spec), "--out", str(out), "--check"]) == 2  # a bad case is bad input, as without
