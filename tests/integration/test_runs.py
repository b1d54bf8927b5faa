"""Full runs: fidelity against an independent scipy integration, Theorem 2's recovery, the tuned
preset's target, the projection box, saving and reloading, and clear errors before any run."""

import json

import numpy as np
import pytest

from afofc_drake import simulation
from afofc_drake.cli import main
from afofc_drake.pages import save_run_with_pages
from afofc_drake.results import load_result
from afofc_drake.scenario import apply_overrides, dump_scenario, load_scenario, preset_names, scenario_from_yaml_text
from afofc_drake.simulation import ARRAY_DOC, simulate
from afofc_drake.studies.recovery import DEFAULT_EPS, run_recovery
from afofc_drake.validation import InputError

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def paper_runs():
    return {fb: simulate(load_scenario(f"paper-{fb}-feedback")) for fb in ("state", "output")}


@pytest.fixture(scope="module")
def tuned_output():
    return simulate(load_scenario("tuned-nominal-output-feedback"))


@pytest.mark.parametrize("feedback", ["state", "output"])
def test_drake_loop_matches_independent_scipy_integration(paper_runs, feedback):
    from scipy_loop import simulate_scipy

    run = paper_runs[feedback]
    q_scipy, _ = simulate_scipy(run.scenario, run.arrays["t"], rtol=1e-10, atol=1e-10)
    err = np.max(np.abs(q_scipy - run.arrays["q"]))
    assert run.arrays["t"][-1] == pytest.approx(16.0)
    assert err < 1e-4, f"paper-{feedback}-feedback: max |q_drake - q_scipy| = {err:.2e} rad over 16 s"


def test_no_sliver_steps_and_the_same_trajectory_as_drakes_plain_config():
    """Drake's error-controlled step, clamped to the maximum step, leaves 4e-16 s slivers before the
    publishes; apply_simulator_config removes them without moving the trajectory."""
    from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
    from pydrake.systems.framework import EventStatus

    from afofc_drake.loop import make_closed_loop_diagram

    scenario = load_scenario("paper-output-feedback", ["duration=8", "steady_start=4"])
    runs = {}
    for label, configure in (("plain", ApplySimulatorConfig), ("ours", simulation.apply_simulator_config)):
        loop = make_closed_loop_diagram(scenario)
        simulator = Simulator(loop.diagram)
        configure(scenario.simulator, simulator)
        times = []
        simulator.set_monitor(lambda context, times=times: (times.append(context.get_time()), EventStatus.Succeeded())[1])
        simulator.Initialize()
        simulator.AdvanceTo(scenario.duration)
        runs[label] = np.diff(times), simulation.collect_arrays(loop, simulator.get_context())["q"]
    (plain_steps, plain_q), (steps, q) = runs["plain"], runs["ours"]
    assert np.sum(plain_steps < 1e-9) > 10, "Drake's plain configuration no longer leaves slivers: drop the stretch"
    assert np.sum(steps < 1e-9) == 0 and len(steps) < len(plain_steps)
    np.testing.assert_allclose(q, plain_q, rtol=0, atol=1e-12)


def test_every_logged_run_keeps_theta_in_its_widened_box(paper_runs, tuned_output):
    for run in [*paper_runs.values(), tuned_output]:
        f, r = run.scenario.controller.fuzzy, run.scenario.controller.robust
        assert run.arrays["theta_min"].min() >= f.lo - f.delta - 1e-9, run.scenario.description
        assert run.arrays["theta_max"].max() <= f.hi + f.delta + 1e-9, run.scenario.description
        assert r.lo - r.delta - 1e-9 <= run.arrays["theta_s"].min()
        assert run.arrays["theta_s"].max() <= r.hi + r.delta + 1e-9
    # the paper preset pushes Theta into the boundary layer: the box is really tested
    assert paper_runs["output"].arrays["theta_min"].min() < paper_runs["output"].scenario.controller.fuzzy.lo


def test_the_nominal_tuned_preset_meets_its_target(tuned_output):
    """The target afofc tune met for the nominal case (issue 17): <= 0.002 rad on both joints within 250 N m, with the
    smooth torque its tune's chatter constraint kept (<= 5 % of each joint's power above 20 Hz, issue 33)."""
    m = tuned_output.to_dict()
    assert tuned_output.scenario.controller.gains.phi_g0 == 1.0 and tuned_output.scenario.feedback == "output"
    assert max(m["steady_rms_error"]) <= 0.002, m["steady_rms_error"]
    assert max(m["peak_torque"]) <= 250.0, m["peak_torque"]
    assert max(m["chatter_share"]) <= 0.05, m["chatter_share"]


@pytest.mark.slow
@pytest.mark.parametrize("condition", [[], ["encoder.counts_per_rev=4096"], ["encoder.noise_std=0.001", "encoder.seed=1"],
                                       ["encoder.delay_samples=1", "encoder.sample_period=0.001"]])
def test_the_tuned_preset_tracks_under_each_sensor_error_within_its_budget(condition):
    """On its 1 kHz clock: <= 0.002 rad on both joints in the nominal case (issue 25's target) with a smooth torque
    (<= 5 % of each joint's power above 20 Hz, issue 33), <= 0.01 rad under each of the three sensor errors
    (issue 33's target: issue 25's 0.005 was met by gains whose torque switched at every tick, docs: smooth
    torque), |tau| <= 250 N m."""
    m = simulate(load_scenario("tuned-output-feedback", condition)).to_dict()
    budget = 0.002 if not condition else 0.01
    assert m["status"] == "ok" and max(m["steady_rms_error"]) <= budget, (condition, m["steady_rms_error"])
    assert max(m["peak_torque"]) <= 250.0, m["peak_torque"]
    if not condition:
        assert max(m["chatter_share"]) <= 0.05, m["chatter_share"]


@pytest.mark.slow
@pytest.mark.parametrize("condition", [[], ["encoder.counts_per_rev=4096"], ["encoder.noise_std=0.001", "encoder.seed=1"],
                                       ["encoder.delay_samples=1", "encoder.sample_period=0.001"],
                                       ["encoder.counts_per_rev=131072", "encoder.delay_samples=1"]])
def test_the_scaled_tuned_preset_tracks_smoothly_under_every_sensor_condition(condition):
    """Issue 43's 2-DOF target, met by the generic structure tuned on the paper's arm: <= 0.01 rad on both joints with
    <= 5 % of each joint's torque power above 20 Hz over the whole run, start included, under the nominal case, the
    comparison's three sensor errors and 2^17 counts read one tick late; the applied torque within 250 N m."""
    outcome = simulate(load_scenario("tuned-scaled-output-feedback", [*condition, "log_period=0.001"]))
    m = outcome.to_dict()
    assert m["status"] == "ok" and max(m["steady_rms_error"]) <= 0.01, (condition, m["steady_rms_error"])
    assert max(outcome.metrics.smoothness.run_chatter_share) <= 0.05, outcome.metrics.smoothness.run_chatter_share
    assert np.max(np.abs(outcome.arrays["tau_applied"])) <= 250.0


def test_paper_preset_tracks_badly_as_the_design_page_predicts(paper_runs):
    # |tau_d| <= 10.1 N m cannot deliver joint 1's ~160 N m: reported, not hidden.
    assert paper_runs["output"].metrics.steady_rms_error[0] > 0.1


def test_recovery_decreases_monotonically_as_eps_shrinks():
    scenario = load_scenario("paper-output-feedback")
    result = run_recovery(scenario, DEFAULT_EPS)
    dev = result.max_deviation
    assert dev.shape == (5, 2)
    for j in range(2):
        assert np.all(np.diff(dev[:, j]) < 0), f"joint {j + 1}: max |q_OF - q_SF| = {dev[:, j]}"
    assert np.all(result.loglog_slope() > 0.5)
    lines = result.csv().splitlines()
    assert lines[0].startswith("eps,max_dev_q1_rad") and len(lines) == 6


def test_result_saves_reloads_and_has_every_array_and_metric(paper_runs, tmp_path):
    run = paper_runs["output"]
    folder = save_run_with_pages(run, tmp_path / "result")
    assert sorted(p.name for p in folder.iterdir()) == ["errors.png", "log.npz", "metrics.json", "replay.html",
                                                        "report.html", "scenario.yaml", "torque.png", "tracking.png"]
    back = load_result(folder)
    assert set(back.arrays) == set(ARRAY_DOC) - {"t_tick", "tau_tick"}  # a continuous loop has no tick
    for key, value in run.arrays.items():
        np.testing.assert_array_equal(back.arrays[key], value)
        assert value.shape[0] == run.arrays["t"].shape[0], key
    assert back.to_dict() == json.loads(json.dumps(run.to_dict()))
    for key in ("rms_error", "max_error", "steady_rms_error", "steady_max_error", "peak_torque",
                "wall_time_s", "real_time_factor", "integrator"):
        assert key in back.to_dict()
    assert dump_scenario(back.scenario) == dump_scenario(run.scenario)  # SimulatorConfig has no ==


def test_failed_save_leaves_no_folder_and_keeps_an_old_one(paper_runs, tmp_path, monkeypatch):
    from afofc_drake.pages import run_pages

    def broken(*_args, **_kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(run_pages, "plot_tracking", broken)  # the pages fail after the data was written
    with pytest.raises(RuntimeError, match="disk full"):
        save_run_with_pages(paper_runs["state"], tmp_path / "new")
    assert list(tmp_path.iterdir()) == []
    old = tmp_path / "old"
    old.mkdir()
    (old / "keep.txt").write_text("previous result")
    with pytest.raises(RuntimeError):
        save_run_with_pages(paper_runs["state"], old)
    assert (old / "keep.txt").read_text() == "previous result"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old"]


@pytest.mark.parametrize("override,field", [
    ("observer.eps=0", "observer.eps"), ("controller.fuzzy.lo=20", "fuzzy"), ("controller.robust.delta=-1", "robust"),
    ("controller.gains.KP=[150, 150, 150]", "controller.gains.KP"), ("feedback=both", "feedback"), ("encoder.counts_per_rev=-5", "counts_per_rev"),
    ("controller.fuzzy.theta0=11", "controller.fuzzy.theta0"), ("simulator.integration_scheme=rk99", "integration_scheme"),
    ("steady_start=20", "steady_start"), ("nonsense.x=1", "nonsense"), ("log_period=9", "log_period"),
    ("plant.m2=0", "plant.m2"), ("controller.gains.Q=[1, 1, 1, -1]", "controller.gains.Q"), ("disturbance.kind=gust", "disturbance.kind"),
    ("smoothness.cutoff=0", "smoothness.cutoff"), ("smoothness.warn_share=1.5", "smoothness.warn_share"),
])
@pytest.mark.usefixtures("no_diagram_build")
def test_invalid_value_is_rejected_naming_the_field_before_any_simulation(override, field):
    with pytest.raises(InputError, match=field):
        simulate(apply_overrides(load_scenario("paper-output-feedback"), [override]))


def test_a_single_value_for_a_list_field_is_named(tmp_path):
    """Older scenarios had a scalar amplitude; yaml_load_typed alone says "'float' object is not iterable"."""
    path = tmp_path / "old.yaml"
    path.write_text("reference: {period: 8.0, amplitude: 1.0}\n")
    with pytest.raises(InputError, match=r"reference\.amplitude must be a list .*single value 1\.0"):
        load_scenario(str(path))
    with pytest.raises(InputError, match=r"gains\.KP must be a list"):
        load_scenario("paper-output-feedback", ["controller.gains.KP=150"])


def test_user_yaml_file_and_overrides(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text("feedback: state\nobserver: {eps: 0.005}\nduration: 4.0\nsteady_start: 2.0\n")
    scenario = load_scenario(str(path), ["controller.gains.KP=[200, 210]"])
    assert scenario.feedback == "state" and scenario.observer.eps == 0.005 and scenario.controller.gains.KP == [200.0, 210.0]
    assert scenario.controller.fuzzy.gamma == 3000.0  # unspecified fields keep the paper defaults
    dumped = dump_scenario(scenario)
    assert dump_scenario(scenario_from_yaml_text(dumped)) == dumped
    assert {"paper-state-feedback", "paper-output-feedback", "tuned-state-feedback",
            "tuned-output-feedback"} <= set(preset_names())
    with pytest.raises(InputError, match="field.subfield=value"):
        apply_overrides(scenario, ["controller.gains.KP"])


def test_cli_run_plot_list_and_errors(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", "paper-state-feedback", "--out", str(out), "--set", "duration=2", "--set", "steady_start=1"]) == 0
    printed = capsys.readouterr().out
    assert "steady_rms_error" in printed and "real-time factor" in printed
    assert load_result(out).scenario.duration == 2.0
    (out / "tracking.png").unlink()
    assert main(["plot", str(out)]) == 0 and (out / "tracking.png").stat().st_size > 10_000
    assert main(["list"]) == 0 and "tuned-output-feedback" in capsys.readouterr().out
    assert main(["run", "paper-state-feedback", "--out", str(tmp_path / "bad"), "--set", "observer.eps=-1"]) == 2
    err = capsys.readouterr().err
    assert "observer.eps" in err and err.count("\n") == 1
    assert not (tmp_path / "bad").exists()
    assert main(["plot", str(tmp_path / "nothing")]) == 2


def test_a_result_folder_travels_without_its_arm_file(tmp_path):
    """A URDF arm's folder keeps the arm's text: moved to where the file is absent, it still plots and replays."""
    import shutil
    from pathlib import Path

    arm = tmp_path / "mine" / "arm.urdf"
    arm.parent.mkdir()
    shutil.copy(Path(__file__).resolve().parents[2] / "examples" / "three_link_arm.urdf", arm)
    scenario = load_scenario("arm-output-feedback", [f"plant=!UrdfArm {{file: {arm}}}", "duration=0.5",
                                                     "steady_start=0.25"])
    folder = save_run_with_pages(simulate(scenario), tmp_path / "run")
    assert (folder / "arm.urdf").read_text().startswith("<robot")
    moved = tmp_path / "elsewhere" / "run"
    moved.parent.mkdir()
    shutil.move(folder, moved)
    shutil.rmtree(arm.parent)  # the arm's file is gone
    assert load_result(moved).scenario.plant.file == str(arm)
    (moved / "tracking.png").unlink()
    (moved / "replay.html").unlink()
    assert main(["plot", str(moved)]) == 0 and (moved / "tracking.png").stat().st_size > 10_000
    assert main(["animate", str(moved)]) == 0 and (moved / "replay.html").stat().st_size > 100_000


def test_a_recovery_whose_runs_fail_is_one_line_not_a_traceback(tmp_path, capsys):
    code = main(["recovery", "--eps", "0.01", "--workers", "1", "--out", str(tmp_path / "rec"),
                 "--set", "controller.fuzzy.gamma=1e30", "--set", "duration=1", "--set", "steady_start=0.5"])
    lines = capsys.readouterr().err.strip().splitlines()
    err = lines[-1]  # the lines before it are the progress, one a run
    assert code == 3 and not any("Traceback" in line for line in lines), lines  # not bad input (2)
    assert err.startswith("afofc: error: recovery: 2 of 2 runs did not finish: state feedback failed"), err
    assert not (tmp_path / "rec").exists()
