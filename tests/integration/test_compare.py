"""Baselines in the controller slot, checked against closed forms, and the side-by-side comparison."""

import csv
import io
import math
from pathlib import Path

import numpy as np
import pytest

from afofc_drake.models import TwoLinkArm, make_loop_plant
from afofc_drake.models.regressors import christoffel_coriolis, two_link_regressor
from afofc_drake.scenario import apply_overrides, load_scenario
from afofc_drake.simulation import Metrics, Outcome, RunStatus, simulate
from afofc_drake.simulation.outcome import Smoothness
from afofc_drake.studies.compare import (
    ANY_ARM_SPEC,
    NOT_APPLICABLE,
    TWO_LINK_SPEC,
    compare_cases,
    compare_table,
    load_compare_spec,
    run_compare,
)
from afofc_drake.systems.slotine_li_controller import SlotineLiController
from afofc_drake.validation import InputError


@pytest.mark.parametrize("arm", [TwoLinkArm(l1=0.7, l2=1.2, m1=3.0, m2=1.5), TwoLinkArm(m1=2.0, vertical=True)])
def test_regressor_times_masses_is_the_closed_form_dynamics(arm):
    rng = np.random.default_rng(3)
    for _ in range(10):
        q, v, a = rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 2), rng.uniform(-5, 5, 2)
        Y = two_link_regressor(arm, q, v, v, a)
        expected = arm.mass_matrix(q) @ a + arm.bias(q, v) + arm.gravity(q)  # the paper's C v: the same product
        np.testing.assert_allclose(Y @ [arm.m1, arm.m2], expected, rtol=1e-12, atol=1e-12)
        # with v_r != v the Christoffel C is the one that enters
        v_r = rng.uniform(-2, 2, 2)
        np.testing.assert_allclose(two_link_regressor(arm, q, v, v_r, a) @ [arm.m1, arm.m2],
                                   arm.mass_matrix(q) @ a + christoffel_coriolis(arm, q, v) @ v_r + arm.gravity(q),
                                   rtol=1e-12, atol=1e-12)


def test_christoffel_coriolis_makes_m_dot_minus_2c_skew():
    arm, rng, h = TwoLinkArm(m2=2.5), np.random.default_rng(4), 1e-6
    for _ in range(5):
        q, v = rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 2)
        m_dot = (arm.mass_matrix(q + h * v) - arm.mass_matrix(q - h * v)) / (2 * h)
        N = m_dot - 2 * christoffel_coriolis(arm, q, v)
        np.testing.assert_allclose(N + N.T, 0.0, atol=1e-8)


def test_slotine_li_block_computes_its_law():
    from afofc_drake.models.plant_config import load_plant_robot
    from afofc_drake.models.regressors import InertialRegressor

    robot = load_plant_robot(TwoLinkArm())
    regressor = InertialRegressor(robot.pin_model, robot.pin_to_drake_v)
    gamma, p0 = np.repeat([2.0, 3.0], 10), regressor.parameters() * 1.1
    dut = SlotineLiController(regressor, Lambda=[5.0, 6.0], K=[100.0, 80.0], Gamma=gamma, p0=p0)
    context = dut.CreateDefaultContext()
    x, xd, ad = np.array([0.1, -0.2, 0.3, 0.4]), np.array([0.2, 0.1, -0.1, 0.5]), np.array([1.0, -2.0])
    dut.GetInputPort("x").FixValue(context, x)
    dut.GetInputPort("x_desired").FixValue(context, xd)
    dut.GetInputPort("a_desired").FixValue(context, ad)
    e1, e2 = xd[:2] - x[:2], xd[2:] - x[2:]
    s = e2 + np.array([5.0, 6.0]) * e1
    Y = regressor(x[:2], x[2:], xd[2:] + np.array([5.0, 6.0]) * e1, ad + np.array([5.0, 6.0]) * e2)
    # The same operations as the block's (one cache entry for both): equal to the last bit.
    calls = []
    dut.regressor = lambda *args: calls.append(args) or regressor(*args)
    np.testing.assert_array_equal(dut.GetOutputPort("tau").Eval(context), Y @ p0 + np.array([100.0, 80.0]) * s)
    np.testing.assert_array_equal(dut.EvalTimeDerivatives(context).CopyToVector(), gamma * (Y.T @ s))
    assert len(calls) == 1, "the output and the derivatives at one context build the regressor once"
    with pytest.raises(InputError, match="slotine_li.K"):
        SlotineLiController(regressor, [5.0, 6.0], [100.0, -1.0], gamma, p0)


def test_slotine_li_takes_any_arm_and_names_a_wrong_length():
    overrides = ["controller=!SlotineLi {Lambda: [10], K: [400]}", "feedback=state"]
    scenario = load_scenario("ur5-output-feedback", [*overrides, "controller.gamma=[50]"])
    assert scenario.controller.K == [400.0] * 6
    with pytest.raises(InputError, match=r"controller.gamma must have 6 entries \(one per joint\) or 1"):
        load_scenario("ur5-output-feedback", [*overrides, "controller.gamma=[50, 50]"])


@pytest.mark.slow
def test_computed_torque_cancels_the_dynamics_and_a_wrong_model_shows():
    # The continuous loop: on a 1 kHz clock the torque held over each tick costs exact cancellation (about 2e-4 rad).
    base = load_scenario("tuned-nominal-output-feedback", ["duration=8", "steady_start=4"])
    controllers = load_compare_spec(TWO_LINK_SPEC).controllers
    exact = simulate(apply_overrides(base, controllers["computed-torque"]))
    wrong = simulate(apply_overrides(base, controllers["computed-torque-mass+30%"]))
    assert max(exact.metrics.steady_rms_error) <= 1e-3, exact.metrics.steady_rms_error
    assert max(wrong.metrics.steady_rms_error) > 1e-4 and \
        max(wrong.metrics.steady_rms_error) > 10 * max(exact.metrics.steady_rms_error), wrong.metrics


@pytest.mark.slow
def test_compare_every_controller_nominal_and_under_the_torque_limit(tmp_path):
    base = load_scenario("tuned-output-feedback", ["duration=8", "steady_start=4"])
    spec = load_compare_spec(TWO_LINK_SPEC)
    assert set(spec.conditions) >= {"nominal", "actuator limit 150 N m"}
    spec.conditions = {k: spec.conditions[k] for k in ("nominal", "actuator limit 150 N m")}
    CONTROLLERS = spec.controllers
    folder = tmp_path / "compare"
    rows, traces = run_compare(base, spec, folder, workers=2)
    assert len(rows) == 2 * len(CONTROLLERS) and set(traces.nominal) == set(CONTROLLERS) and not traces.payload
    for r in rows:
        m = r.outcome.to_dict()
        assert m["status"] == "ok", (r.controller, r.condition, m.get("message"))
        for key in ("steady_rms_error", "steady_max_error", "peak_torque", "torque_tv_per_s"):
            assert np.all(np.isfinite(m[key])), (r.controller, r.condition, key)
        if r.condition.startswith("actuator limit"):
            assert max(m["peak_applied_torque"]) <= 150.0 + 1e-9, (r.controller, m["peak_applied_torque"])
        if r.controller.startswith("fuzzy"):  # Theta and theta_s in their widened boxes
            f = base.controller.fuzzy
            assert f.lo - f.delta - 1e-9 <= m["theta_min"] and m["theta_max"] <= f.hi + f.delta + 1e-9
    for result in traces.nominal.values():
        assert all(np.all(np.isfinite(v)) for v in result.arrays.values())
    table = (folder / "compare.md").read_text()
    body = [line for line in table.splitlines() if line.startswith("| ") and not line.startswith("| controller")]
    assert len(body) == len(CONTROLLERS) and sum(line.count("**") for line in body) == 2 * 2  # one best a condition
    parsed = list(csv.DictReader(io.StringIO((folder / "compare.csv").read_text())))
    assert len(parsed) == 14 and {p["status"] for p in parsed} == {"ok"}
    assert all(k in (folder / "report.html").read_text() for k in CONTROLLERS)
    for name in ("compare.png", "nominal_errors.png"):
        assert (folder / name).stat().st_size > 10_000
    assert compare_table(rows).startswith("Steady RMS")


def test_the_any_arm_spec_sizes_its_values_by_the_arm_and_reports_what_cannot_apply():
    spec = load_compare_spec(ANY_ARM_SPEC)
    ur5 = load_scenario("arm-output-feedback", ["plant=!LibraryRobot {name: ur5}"])
    cases, na = compare_cases(ur5, spec)
    assert not na and len(cases) == len(spec.controllers) * len(spec.conditions)
    by_name = {c.run: c.scenario for c in cases}
    disturbed = by_name["fuzzy-output-feedback | disturbance 5% of effort, 0.5 Hz"]
    np.testing.assert_allclose(disturbed.disturbance.amplitude, 0.05 * np.array([150, 150, 150, 28, 28, 28]))
    limited = by_name["pd | actuator limit 50% of effort"]
    np.testing.assert_allclose(limited.actuation.values, [75, 75, 75, 14, 14, 14])
    from afofc_drake.models.robots import load_robot, mass_matrix_at

    inertia = np.diag(mass_matrix_at(load_robot("ur5").plant, ur5.home))
    np.testing.assert_allclose(by_name["pd | nominal"].controller.kp, 57.0 * inertia)
    # The paper's arm declares no effort limit: the effort-sized conditions are rows with their reason.
    cases, na = compare_cases(load_scenario("tuned-output-feedback"), spec)
    assert {r.condition for r in na} == {"disturbance 5% of effort, 0.5 Hz", "constant disturbance 5% of effort",
                                         "actuator limit 50% of effort", "friction 2% of effort"}
    assert all(r.outcome.status == NOT_APPLICABLE and "no effort limit" in r.outcome.message for r in na)
    # A two-link-only condition on the UR5: a row, never a crash.
    cases, na = compare_cases(ur5, load_compare_spec(TWO_LINK_SPEC))
    assert any(r.condition == "masses +30%" and r.outcome.status == NOT_APPLICABLE for r in na)


@pytest.mark.parametrize("spec_path,base,shape", [(TWO_LINK_SPEC, "tuned-output-feedback", (7, 10)),
                                                  (ANY_ARM_SPEC, "ur5-output-feedback", (7, 9))])
def test_the_shipped_specs_apply_whole_to_their_arms(spec_path, base, shape):
    spec = load_compare_spec(spec_path)
    cases, na = compare_cases(load_scenario(base), spec)
    assert (len(spec.controllers), len(spec.conditions)) == shape and not na, [r.outcome.message for r in na]
    assert len(cases) == shape[0] * shape[1]


def test_the_payload_is_sized_by_the_arms_moving_mass():
    from afofc_drake.studies.conditions import moving_mass

    ur5 = load_scenario("arm-output-feedback", ["plant=!LibraryRobot {name: ur5}"])
    cases, _ = compare_cases(ur5, load_compare_spec(ANY_ARM_SPEC))
    payload = next(c.scenario.payload.mass for c in cases if c.values["condition"].startswith("payload"))
    mass = moving_mass(make_loop_plant(ur5.plant))
    assert 15.0 < mass < 20.0 and payload == pytest.approx(0.12 * mass, rel=1e-12), (mass, payload)


@pytest.mark.parametrize("entry,message", [
    ("controllers: {pd: ['controller=!Pd {}', controller.kpp=1]}", r"controllers.pd: 'controller.kpp=1' names no "),
    ("controllers: {pd: ['controller=!Pdd {}']}", r"controllers.pd: 'controller=!Pdd \{\}': unknown tag !Pdd"),
    ("controllers: {pd: ['controller=!Pd {kdd: [1]}']}", r"controller.kdd: unknown field \(did you mean kd\?\)"),
    ("conditions: {nominal: [], noisy: [encoder.noise=0.1]}", r"conditions.noisy: 'encoder.noise=0.1' names no"),
])
def test_a_typo_in_a_compare_spec_is_one_line_before_any_run(entry, message):
    base = {"controllers": "controllers: {pd: ['controller=!Pd {}']}", "conditions": "conditions: {nominal: []}"}
    base[entry.split(":")[0]] = entry
    with pytest.raises(InputError, match=message):
        load_compare_spec(text="base: tuned-output-feedback\n" + "\n".join(base.values()) + "\n")


def test_a_field_of_another_variant_is_not_a_typo_but_a_row_that_cannot_apply():
    spec = load_compare_spec(text="base: tuned-output-feedback\ncontrollers: {pd: ['controller=!Pd {kp: [150], kd: [120]}']}\n"
                                  "conditions: {nominal: [], heavy: [plant.m1=5.2]}\n")
    _, na = compare_cases(load_scenario("ur5-output-feedback"), spec)
    assert [(r.condition, r.outcome.status) for r in na] == [("heavy", NOT_APPLICABLE)]


def test_no_best_is_marked_among_cells_that_all_fail_to_track():
    from afofc_drake.studies.compare import CompareRow

    def ok(rms):
        return Outcome(None, RunStatus.OK, metrics=Metrics(peak_applied_torque=[1.0], steady_rms_error=[rms]))

    rows = [CompareRow("a", "payload", ok(1.1)), CompareRow("b", "payload", ok(1.3))]
    def bold_cells(table):
        return sum(line.count("**") for line in table.splitlines() if line.startswith("| ") and "controller" not in line)

    assert bold_cells(compare_table(rows)) == 2 and bold_cells(compare_table(rows, track_limit=0.25)) == 0


def test_the_best_cell_is_marked_only_among_the_cells_that_do_not_chatter():
    from afofc_drake.studies.compare import CompareRow

    def cell(rms, share, tv):
        smooth = Smoothness([share, share / 10], [math.nan] * 2, [tv, 1.0], math.nan, math.nan)
        return Outcome(None, RunStatus.OK, metrics=Metrics(peak_applied_torque=[100.0, 50.0],
                                                           steady_rms_error=[rms, rms / 2], smoothness=smooth))

    rows = [CompareRow("chattering", "nominal", cell(0.001, 0.9, 13000.0)),  # best tracking, won by chatter
            CompareRow("smooth", "nominal", cell(0.002, 0.01, 40.0)),
            CompareRow("smooth", "noise", cell(0.003, 0.01, 40.0)),
            CompareRow("chattering", "noise", cell(0.001, 0.06, 900.0))]  # just above 5 %
    table = compare_table(rows, track_limit=0.5, chatter_limit=0.05, cutoff=20.0)
    lines = {line.split(" | ")[0][2:]: line for line in table.splitlines() if line.startswith("| ")}
    assert lines["smooth"] == "| smooth | **0.002 (100; 1 %; 40)** | **0.003 (100; 1 %; 40)** |", table
    assert lines["chattering"] == "| chattering | *0.001 (100; 90 %; 13000)* | *0.001 (100; 6 %; 900)* |", table
    assert "at most 5 % above 20 Hz" in table
    # Judged on tracking alone (no chatter limit), the chattering cell wins.
    assert "| chattering | **0.001 (100; 90 %; 13000)** |" in compare_table(rows[:2], track_limit=0.5)
    # Where every cell chatters, none is best.
    assert "**" not in compare_table(rows[:1], chatter_limit=0.05).split("\n", 2)[2]


SMALL_SPEC = """
base: tuned-output-feedback
set: [duration=1, steady_start=0.5]
controllers:
  fuzzy: []
  pd: ["controller=!Pd {kp: [150], kd: [120]}", feedback=state]
  ct: ["controller=!ComputedTorque {}", feedback=state]
conditions:
  nominal: []
  noise: [encoder.noise_std=0.001]
  delay: [encoder.delay_samples=1]
"""


@pytest.mark.slow
def test_a_killed_comparison_resumes_without_running_a_finished_pair_again(tmp_path):
    import signal

    from study_process import signal_after_rows

    from afofc_drake.studies.rows import read_rows

    spec = tmp_path / "spec.yaml"
    spec.write_text(SMALL_SPEC)
    out = tmp_path / "compare"
    signal_after_rows(["compare", "--spec", str(spec), "--out", str(out), "--workers", "1"], out / "compare.csv", 3,
                      signal.SIGKILL).wait()
    before = read_rows(out / "compare.csv")
    assert 3 <= len(before) < 9, f"the kill should land mid-comparison, found {len(before)} rows"
    from afofc_drake.cli import main

    assert main(["compare", "--spec", str(spec), "--out", str(out), "--workers", "2"]) == 0
    after = read_rows(out / "compare.csv")
    assert len(after) == 9 and len({r["run"] for r in after}) == 9, [r["run"] for r in after]
    by_run = {r["run"]: r for r in after}
    for row in before:  # a finished pair was kept as it was, not run again (its wall time is the first run's)
        assert by_run[row["run"]] == row
    assert (out / "compare.md").is_file() and (out / "nominal_errors.png").stat().st_size > 10_000
    other = tmp_path / "other.yaml"
    other.write_text(SMALL_SPEC.replace("duration=1", "duration=2"))
    with pytest.raises(InputError, match="holds another comparison"):
        run_compare(load_scenario("tuned-output-feedback"), load_compare_spec(other), out, workers=1)


def test_the_command_line_set_has_the_last_word_over_the_spec_s_set(tmp_path, monkeypatch):
    """`afofc compare --spec S --set duration=0.5`: the run is 0.5 s long although the spec sets duration=1, and the
    spec the folder keeps (compare.yaml) holds both sets, the command line's last."""
    from afofc_drake.cli import main
    from afofc_drake.studies import compare

    given = {}

    def run_compare(base, spec, folder, **_):  # what the command hands the study, without running it
        given.update(base=base, spec=spec)
        folder.mkdir()
        (folder / "compare.md").write_text("")

    monkeypatch.setattr(compare, "run_compare", lambda base, spec, folder, **kw: run_compare(base, spec, Path(folder)))
    (tmp_path / "spec.yaml").write_text(SMALL_SPEC)
    out = tmp_path / "compare"
    assert main(["compare", "--spec", str(tmp_path / "spec.yaml"), "--set", "duration=0.5", "--out", str(out)]) == 0
    assert given["spec"].set == ["duration=1", "steady_start=0.5", "duration=0.5"]
    assert apply_overrides(given["base"], given["spec"].set).duration == 0.5  # as run_compare applies it


def test_a_spec_keeps_the_order_of_its_controllers_and_conditions():
    """The table's rows and columns are in the spec's order, as written (not sorted)."""
    import yaml

    written = yaml.safe_load(TWO_LINK_SPEC.read_text())
    spec = load_compare_spec(TWO_LINK_SPEC)
    assert list(spec.controllers) == list(written["controllers"]) and list(spec.conditions) == list(written["conditions"])
    assert list(spec.conditions) != sorted(spec.conditions)  # the check can fail: this spec is not in sorted order


def test_a_run_stopped_at_its_budget_reads_over_budget_not_as_a_failure():
    from afofc_drake.studies.compare import OVER_BUDGET, CompareRow

    ok = Outcome(None, RunStatus.OK, metrics=Metrics(peak_applied_torque=[1.0], steady_rms_error=[0.1]))
    rows = [CompareRow("a", "nominal", ok), CompareRow("a", "noise", Outcome(None, RunStatus.TIMEOUT, "x")),
            CompareRow("b", "nominal", ok), CompareRow("b", "noise", Outcome(None, RunStatus.FAILED, "y"))]
    body = {line.split(" | ")[0]: line for line in compare_table(rows).splitlines() if line.startswith("| ")}
    assert body["| a"].endswith(f"| {OVER_BUDGET} |") and body["| b"].endswith("| failed |"), body


@pytest.mark.slow
def test_each_controller_s_budget_comes_from_its_own_nominal_run(tmp_path):
    from afofc_drake.studies.compare import _budgets, csv_columns, row_values
    from afofc_drake.studies.engine import engine, wall_budget
    from afofc_drake.studies.rows import RowFile

    spec = load_compare_spec(text=SMALL_SPEC.replace("  ct: [\"controller=!ComputedTorque {}\", feedback=state]\n", "")
                             + "wall_budget_factor: 3\nmin_wall_budget: 0.001\n")
    base = apply_overrides(load_scenario(spec.base), spec.set)
    cases, _ = compare_cases(base, spec)
    rows = RowFile(tmp_path / "compare.csv", csv_columns(2))

    def on_done(case, outcome):
        rows.append(row_values(case.run, case.values["controller"], case.values["condition"], outcome, 2))

    with engine(workers=1) as client:
        budgets = _budgets(spec, base, cases, rows, client, on_done)
    nominal = {r["controller"]: r for r in rows.rows}
    assert set(nominal) == {"fuzzy", "pd"} and {r["condition"] for r in rows.rows} == {"nominal"}, rows.rows
    assert all(r["status"] == "ok" for r in rows.rows), rows.rows
    # Each from its own row's wall time (as written, 3 digits), not the base's alone
    assert budgets == {k: wall_budget(float(nominal[k]["wall_time_s"]), 3.0, 0.001) for k in ("fuzzy", "pd")}
