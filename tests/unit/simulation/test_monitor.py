"""The progress line says when the integrator's step has collapsed, and names the likely cause; a run whose step
stays collapsed stops itself."""

import numpy as np
import pytest

from afofc_drake.scenario import likely_causes, load_scenario
from afofc_drake.simulation import ProgressReport, simulate


def test_a_collapsed_step_is_reported_with_the_likely_cause_and_stops_the_run():
    from afofc_drake.simulation.monitor import COLLAPSE_WINDOW, COLLAPSED_STEP_FRACTION

    scenario = load_scenario("paper-output-feedback", ["observer.eps=1e-7", "duration=2", "steady_start=1"])
    reports = []
    result = simulate(scenario, progress=reports.append, progress_every=1e-3)  # no wall budget: it must end itself
    m = result.to_dict()
    assert m["status"] == "failed" and m["message"].startswith("the step collapsed at t = "), m["message"]
    steps = m["integrator"]["num_steps_taken"]
    # The first window below the floor stops it (the monitor also sees the initial context: one look more than steps).
    assert f"over the last {COLLAPSE_WINDOW} steps" in m["message"] and steps < 2 * COLLAPSE_WINDOW, steps
    floor = COLLAPSED_STEP_FRACTION * scenario.simulator.max_step_size
    assert m["t_end"] < steps * floor, (m["t_end"], steps * floor)
    assert reports, "no progress report"
    last = reports[-1]
    assert last.collapsed and last.mean_step < floor, last
    line = last.line()
    assert "the step has collapsed" in line and "observer.eps = 1e-07" in line, line
    assert last.likely_cause == likely_causes(scenario)


def test_a_healthy_run_reports_no_collapse():
    report = ProgressReport(t=1.0, duration=16.0, wall=2.0, mean_step=0.005, collapsed=False, likely_cause="x")
    assert "collapsed" not in report.line() and "step 0.005 s" in report.line()


def test_limit_flags_measure_the_share_at_the_budget_and_a_reference_beyond_the_limits():
    from afofc_drake.simulation.metrics import limit_flags

    t = np.linspace(0.0, 2.0, 201)  # steady window t >= 1: 101 samples
    tau = np.column_stack([np.where(t >= 1.5, 10.0, 3.0), np.full_like(t, 2.0), np.full_like(t, -7.0)])
    q_desired = np.column_stack([0.5 * np.sin(t), np.zeros_like(t), 1.2 * np.ones_like(t)])
    flags = limit_flags({"t": t, "tau": tau, "q_desired": q_desired}, 1.0, [10.0, np.inf, 7.0],
                        lower=[-1.0, -1.0, -1.0], upper=[1.0, 1.0, 1.0])
    share = flags.time_at_bound
    assert share[0] == pytest.approx(51 / 101) and np.isnan(share[1]) and share[2] == 1.0, share
    assert len(flags.warnings) == 3, flags.warnings
    assert flags.warnings[0].startswith("joint 1 sits at its torque budget (10 N m) 50 %")
    assert flags.warnings[2].startswith("the reference takes joint 3 over its position limits")
    calm = limit_flags({"t": t, "tau": 0.5 * tau, "q_desired": 0.5 * q_desired}, 1.0, [10.0, np.inf, 7.0],
                       lower=[-1.0] * 3, upper=[1.0] * 3)
    assert calm.warnings == [] and calm.time_at_bound[0] == 0.0
    # A joint with no limits (a URDF's lower = upper = 0, as double_pendulum_simple's) does not warn.
    free = limit_flags({"t": t, "tau": 0.5 * tau, "q_desired": q_desired}, 1.0, [10.0, np.inf, 7.0],
                       lower=[0.0, 0.0, -1.0], upper=[0.0, 0.0, 1.0])
    assert len(free.warnings) == 1 and free.warnings[0].startswith("the reference takes joint 3"), free


def test_a_period_check_reads_each_period_s_worst_rms_changes_no_number_and_can_stop_the_run():
    from afofc_drake.simulation import PeriodCheck
    from afofc_drake.simulation.metrics import window_worst_rms

    scenario = load_scenario("paper-output-feedback", ["duration=3", "steady_start=2", "reference.period=1"])
    plain = simulate(scenario)
    seen = []
    watched = simulate(scenario, period_check=PeriodCheck(1.0, lambda p, v: seen.append((p, v)) or False))
    assert watched.metrics.steady_rms_error == plain.metrics.steady_rms_error, "the check added a step boundary"
    err = plain.arrays["q_desired"] - plain.arrays["q"]
    t = plain.arrays["t"]
    expected = [(p, float(np.max(np.sqrt(np.mean(err[(t >= p - 1) & (t <= p)] ** 2, axis=0))))) for p in (1, 2)]
    assert seen == expected, (seen, expected)  # the periods before the end; the last is the run's own metric
    assert window_worst_rms(t, err, 5.0, 6.0) != window_worst_rms(t, err, 5.0, 6.0)  # no sample: NaN, not 0
    halves = []
    simulate(scenario, period_check=PeriodCheck(1.0, lambda p, v: halves.append((p, v)) or False, window=0.5))
    expected = [(p, float(np.max(np.sqrt(np.mean(err[(t >= p - 0.5) & (t <= p)] ** 2, axis=0))))) for p in (1, 2)]
    assert halves == expected and halves != seen, (halves, expected)  # the second half of each period
    stopped = simulate(scenario, period_check=PeriodCheck(1.0, lambda p, v: p == 1))
    assert stopped.status == "pruned" and "period 1" in stopped.message
    assert 1.0 <= stopped.metrics.t_end < 1.2, stopped.metrics.t_end


def test_the_steady_bound_is_below_the_final_figure_at_every_time_and_stops_a_run_only_above_it():
    from afofc_drake.simulation import SteadyBound
    from afofc_drake.simulation.metrics import steady_rms_lower_bound, steady_samples_at_most

    scenario = load_scenario("paper-output-feedback", ["duration=3", "steady_start=1.5"])
    plain = simulate(scenario)
    t, err = plain.arrays["t"], plain.arrays["q_desired"] - plain.arrays["q"]
    final = max(plain.metrics.steady_rms_error)
    most = steady_samples_at_most(1.5, 3.0, scenario.log_period)
    count = int(np.count_nonzero(t >= 1.5))
    assert count <= most <= count + 3, (count, most)
    prefixes = [steady_rms_lower_bound(t[:k], err[:k], 1.5, most) for k in range(1, t.size + 1)]
    assert prefixes[0] == 0.0 and np.all(np.diff(prefixes) >= 0), "the bound only grows as samples come"
    assert max(prefixes) <= final, (max(prefixes), final)
    # At the end only the spare samples separate the bound from the figure: sqrt(count / most) of it.
    assert prefixes[-1] == pytest.approx(final * np.sqrt(count / most), rel=1e-12)
    # Above the final figure the run is never stopped and its numbers do not change; below it, it stops early.
    kept = simulate(scenario, steady_bound=SteadyBound(final * 1.0001, every=0.05))
    assert kept.status == "ok" and kept.metrics.steady_rms_error == plain.metrics.steady_rms_error
    stopped = simulate(scenario, steady_bound=SteadyBound(final / 4, every=0.05))
    assert stopped.status == "pruned" and stopped.metrics.t_end < 3.0, stopped.message
    assert final / 4 < stopped.metrics.steady_rms_lower_bound <= final, stopped.to_dict()