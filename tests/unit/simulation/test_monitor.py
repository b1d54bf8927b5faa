"""The progress line says when the integrator's step has collapsed, and names the likely cause."""

from afofc_drake.scenario import likely_causes, load_scenario
from afofc_drake.simulation import ProgressReport, simulate


def test_a_collapsed_step_is_reported_with_the_likely_cause():
    scenario = load_scenario("paper-output-feedback", ["observer.eps=1e-7", "duration=2", "steady_start=1"])
    reports = []
    result = simulate(scenario, wall_budget=3.0, progress=reports.append, progress_every=0.5)
    assert result.metrics["status"] == "timeout", result.metrics
    assert reports, "no progress report in 3 s of wall time"
    last = reports[-1]
    assert last.collapsed and last.mean_step < 1e-4 * scenario.simulator.max_step_size, last
    line = last.line()
    assert "the step has collapsed" in line and "observer.eps = 1e-07" in line, line
    assert last.likely_cause == likely_causes(scenario)


def test_a_healthy_run_reports_no_collapse():
    report = ProgressReport(t=1.0, duration=16.0, wall=2.0, mean_step=0.005, collapsed=False, likely_cause="x")
    assert "collapsed" not in report.line() and "step 0.005 s" in report.line()
