"""The docs' tables are made from result files: a row per folder, the figures as written, an error when empty."""

import json

import pytest

from afofc_drake.pages.tables import COMMAND_FILE, arms_markdown, recovery_markdown, runs_markdown


def _run(folder, rms, steps=10, command=None, **extra):
    folder.mkdir(parents=True)
    metrics = {"status": "ok", "steady_rms_error": rms, "steady_max_error": [2 * v for v in rms],
               "peak_torque": [5.0] * len(rms), "peak_applied_torque": [5.0] * len(rms),
               "effort_limits": [10.0] * len(rms), "real_time_factor": 3.25, "integrator": {"num_steps_taken": steps},
               **extra}
    (folder / "metrics.json").write_text(json.dumps(metrics))
    if command:
        (folder / COMMAND_FILE).write_text(command + "\n")


def test_a_row_per_run_folder_with_its_figures(tmp_path):
    _run(tmp_path / "b-run", [0.25, 0.5], steps=42, command="afofc run b")
    _run(tmp_path / "a-run", [0.125, 0.0625])
    lines = runs_markdown(tmp_path).splitlines()
    assert lines[2].startswith("| `a-run` | ok | 0.125, 0.0625 | 0.25, 0.125 |") and lines[3].endswith("| 42 |")
    arms = arms_markdown(tmp_path).splitlines()  # only the folder with a command
    # A run from before the smoothness metrics: its cells say so ("-")
    assert len(arms) == 3 and arms[2] == "| `afofc run b` | ok | 0.5 | 0.25, 0.5 | 0.50 | - | - | 3.2 | 42 |"


def test_the_arms_table_gives_the_worst_joints_chatter_share_and_torque_rate(tmp_path):
    _run(tmp_path / "panda", [0.002, 0.001], command="afofc run arm", chatter_share=[0.77, 0.99],
         max_torque_rate=[1.5e5, 2.0e3])
    assert arms_markdown(tmp_path).splitlines()[2] == ("| `afofc run arm` | ok | 0.002 | 0.002, 0.001 | 0.50 | 99 % "
                                                       "| 1.5e+05 | 3.2 | 10 |")


def test_the_recovery_table_reads_the_csv(tmp_path):
    path = tmp_path / "recovery.csv"
    path.write_text("eps,max_dev_q1_rad,max_dev_q2_rad\n0.01,0.0076,0.0075\n0.005,0.0037,0.0033\n")
    assert recovery_markdown(path).splitlines()[2:] == ["| 0.01 | 0.0076 | 0.0075 |", "| 0.005 | 0.0037 | 0.0033 |"]


def test_an_empty_folder_is_an_error_not_an_empty_table(tmp_path):
    with pytest.raises(FileNotFoundError, match="no run folders"):
        runs_markdown(tmp_path)


def test_the_field_reference_lists_every_field_of_every_variant_with_its_default():
    from afofc_drake.pages.tables import scenario_fields_markdown

    text = scenario_fields_markdown()
    for row in ("| `observer.eps` | `0.01` | [s] observer time scale", "| `controller.gains.KP` | `[150.0, 150.0]` | [1/s^2]",
                "| `controller.kp` | `[150.0, 150.0]` | [N m/rad] per joint", "**`controller: !Python`**",
                "| `plant.file` | `''` |", "| `simulator.max_step_size` | `0.01` |", "| `payload.at_time` | `4` | [s]"):
        assert row in text, row
    assert "**`controller: !Fuzzy`** (the default)" in text and "**`controller: !Pd`** |" in text


def test_a_compare_cell_reads_the_worst_joint_or_the_status(tmp_path):
    from afofc_drake.pages.tables import compare_cell

    path = tmp_path / "compare.csv"
    path.write_text("controller,condition,status,steady_rms_q1,steady_rms_q2,chatter_q1,chatter_q2,"
                    "torque_tv_per_s_q1,torque_tv_per_s_q2,torque_rate_q1,torque_rate_q2,message\n"
                    "fuzzy,nominal,ok,0.00012,0.00051,0.95,0.5,12500,900,1.5e5,2e4,\n"
                    "fuzzy,noise,timeout,nan,nan,nan,nan,nan,nan,nan,nan,past 300 s\n")
    assert compare_cell(path, "fuzzy", "nominal") == "0.00051 rad"
    assert compare_cell(path, "fuzzy", "nominal", "chatter") == "95 %"
    assert compare_cell(path, "fuzzy", "nominal", "tv") == "1.25e+04 N m/s"
    assert compare_cell(path, "fuzzy", "nominal", "rate") == "1.5e+05 N m/s"
    assert compare_cell(path, "fuzzy", "noise", "chatter") == "timeout"
    with pytest.raises(KeyError, match="'pd' \\| 'nominal'"):
        compare_cell(path, "pd", "nominal")
    with pytest.raises(KeyError, match="unknown compare cell figure 'jerk'"):
        compare_cell(path, "fuzzy", "nominal", "jerk")


def test_a_sweep_table_names_the_arm_by_its_file_and_the_worst_joint(tmp_path):
    from afofc_drake.pages.tables import sweep_markdown

    (tmp_path / COMMAND_FILE).write_text("afofc sweep s.yaml --out F\n")
    (tmp_path / "sweep.csv").write_text(
        "run,plant,controller.joint_scale.source,status,message,steady_rms_q1,steady_rms_q2,peak_torque_q1,"
        "peak_torque_q2,wall_time_s\n"
        "run-0001,!UrdfArm {file: b/urdf/z1.urdf},per_unit_effort,ok,,0.5,0.25,1,2,3.0\n"
        "run-0000,!UrdfArm {file: a/urdf/panda.urdf},per_unit_inertia,ok,,0.01,0.03,1,2,4.5\n")
    lines = sweep_markdown(tmp_path).splitlines()
    assert lines[0] == "`afofc sweep s.yaml --out F`"
    assert lines[2] == "| plant | controller.joint_scale.source | status | worst steady RMS [rad] | worst joint | wall time [s] |"
    assert lines[4:] == ["| panda | per_unit_inertia | ok | 0.03 | 2 | 4.5 |", "| z1 | per_unit_effort | ok | 0.5 | 1 | 3.0 |"]


def test_a_tune_over_conditions_shows_its_base_and_its_best_trial(tmp_path):
    from afofc_drake.pages.tables import tune_conditions_markdown

    (tmp_path / "trials.csv").write_text(
        "trial,x,status,reason,objective,objective[nominal],objective[noise],steady_rms_q1,steady_rms_q2,"
        "peak_torque_q1,peak_torque_q2,wall_time_s\n"
        "0,1,ok,,0.011,0.002,0.011,0.001,0.002,200,240,5\n1,2,ok,,0.004,0.003,0.004,0.002,0.003,249,230,5\n"
        "2,3,failed,diverged,,,,nan,nan,nan,nan,1\n")
    lines = tune_conditions_markdown(tmp_path).splitlines()
    assert lines[2] == "| 0 (the base) | 0.002 | 0.011 | 0.011 | 0.001, 0.002 | 240 |"
    assert lines[3] == "| 1 (the best) | 0.003 | 0.004 | 0.004 | 0.002, 0.003 | 249 |" and len(lines) == 4


def test_the_pruning_table_reads_each_bench_result(tmp_path):
    from afofc_drake.pages.tables import pruning_markdown

    (tmp_path / "a.json").write_text(json.dumps({
        "spec": "s.yaml", "pruner": {"kind": "percentile", "percentile": 25.0, "warmup_trials": 5},
        "pruned": {"wall_s": 400.4, "best": 0.0037, "pruned": 20, "trials": 40},
        "unpruned": {"wall_s": 800.0, "best": 0.004, "pruned": 0, "trials": 40}, "speedup": 1.998, "best_ratio": 0.925}))
    (tmp_path / "b.json").write_text(json.dumps({
        "spec": "s.yaml", "pruner": {"kind": "median", "percentile": 50.0, "warmup_trials": 3, "window": 0.5},
        "pruned": {"wall_s": 500.0, "best": 0.005, "pruned": 10, "trials": 40},
        "unpruned": {"wall_s": 800.0, "best": 0.004, "pruned": 0, "trials": 40}, "speedup": 1.6, "best_ratio": 1.25}))
    (tmp_path / "c.json").write_text(json.dumps({
        "spec": "s.yaml", "pruner": {"kind": "percentile", "percentile": 40.0, "warmup_trials": 5, "window": 1.0,
                                     "mid_run": False, "bound": True},
        "mode": "side by side, 1 worker each", "same_draws": 22,
        "pruned": {"wall_s": 500.0, "best": 0.004, "pruned": 10, "trials": 40},
        "unpruned": {"wall_s": 800.0, "best": 0.004, "pruned": 0, "trials": 40}, "speedup": 1.6, "best_ratio": 1.0}))
    lines = pruning_markdown(tmp_path).splitlines()
    # a result from before the window and the rules were choices reads as period reports over the whole period
    assert lines[2] == ("| `s.yaml` | 25th percentile on reports over the whole period, 5 warm-up trials | one after "
                        "the other, 2 workers | 40 | 20 | 400 / 800 | 2.00x | 0.0037 / 0.004 | 0.93 | not kept |")
    assert lines[3] == ("| `s.yaml` | median on reports over the last 0.5 of each period, 3 warm-up trials | one after the "
                        "other, 2 workers | 40 | 10 | 500 / 800 | 1.60x | 0.005 / 0.004 | 1.25 | not kept |")
    assert lines[4] == ("| `s.yaml` | 40th percentile on the finished conditions' bound, 5 warm-up trials | side by side, "
                        "1 worker each | 40 | 10 | 500 / 800 | 1.60x | 0.004 / 0.004 | 1.00 | 22 |")
    with pytest.raises(FileNotFoundError):
        pruning_markdown(tmp_path / "none")
