"""Theorem 2 measured: the same scenario under state and output feedback for a list of eps."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from afofc_drake.pages.plots import plot_recovery
from afofc_drake.pages.report import csv_page
from afofc_drake.results.atomic import AtomicFolder
from afofc_drake.results.files import RECOVERY_CSV, RECOVERY_FIGURE, REPORT_FILE
from afofc_drake.scenario import Scenario, check_scenario
from afofc_drake.simulation import Outcome
from afofc_drake.studies.engine import Case, RunsNotFinished, engine, run_cases
from afofc_drake.studies.progress import Progress


class RecoveryFailed(RunsNotFinished):
    """A run of the recovery did not finish: one line naming it, its status and why (the scenario's settings are
    what to change)."""

DEFAULT_EPS = (0.04, 0.02, 0.01, 0.005, 0.0025)


@dataclasses.dataclass
class RecoveryResult:
    eps: list[float]
    max_deviation: np.ndarray  # (len(eps), n) [rad] max_t |q_OF(t) - q_SF(t)| per joint
    steady_rms_state: list[float]  # [rad] per joint, state feedback
    steady_rms_output: np.ndarray  # (len(eps), n) [rad]
    state_feedback: Outcome

    def loglog_slope(self) -> np.ndarray:
        """Least-squares slope of log max deviation against log eps, per joint."""
        x = np.log(np.asarray(self.eps))
        return np.array([np.polyfit(x, np.log(col), 1)[0] for col in self.max_deviation.T])

    def csv(self) -> str:
        n = self.max_deviation.shape[1]
        head = ["eps"] + [f"max_dev_q{j + 1}_rad" for j in range(n)] + \
               [f"steady_rms_of_q{j + 1}_rad" for j in range(n)] + [f"steady_rms_sf_q{j + 1}_rad" for j in range(n)]
        rows = [",".join(head)]
        for i, e in enumerate(self.eps):
            vals = [e, *self.max_deviation[i], *self.steady_rms_output[i], *self.steady_rms_state]
            rows.append(",".join(f"{v:.9g}" for v in vals))
        return "\n".join(rows) + "\n"

    def save(self, folder) -> Path:
        """recovery.csv, recovery.png and report.html, atomically."""
        slopes = ", ".join(f"{v:.2f}" for v in self.loglog_slope())
        with AtomicFolder(folder) as tmp:
            (tmp / RECOVERY_CSV).write_text(self.csv())
            plot_recovery(self, tmp / RECOVERY_FIGURE)
            (tmp / REPORT_FILE).write_text(csv_page(
                "Theorem 2: output feedback recovers state feedback",
                f"max_t |q_OF(t) - q_SF(t)| per joint for each observer eps [s]; fitted log-log slope per joint: "
                f"{slopes}. Data: <a href=\"{RECOVERY_CSV}\">{RECOVERY_CSV}</a>.", self.csv(), [RECOVERY_FIGURE]))
        return Path(folder)


def run_recovery(scenario: Scenario, eps_values=DEFAULT_EPS,
                 progress: Progress | None = None, workers: int | None = None,
                 scheduler: str | None = None, client=None, run_timeout: float | None = None) -> RecoveryResult:
    """max |q_OF - q_SF| for each eps, the runs as cases on the study engine (``studies.engine.run_cases``).

    Everything is validated before the first run. Every run is let finish (each within ``run_timeout`` [s] of
    wall time, when given); then, if any failed or timed out, ``RecoveryFailed`` names each, in one line.
    """
    eps_values = [float(e) for e in eps_values]
    state = Case("state feedback", {}, dataclasses.replace(scenario, feedback="state"))
    cases = [state] + [Case(f"output feedback, eps = {e:g}", {"observer.eps": repr(e)}, dataclasses.replace(
        scenario, feedback="output", observer=dataclasses.replace(scenario.observer, eps=e))) for e in eps_values]
    for case in cases:  # every case checked before the first run (a CheckedScenario's replace was checked)
        case.scenario = check_scenario(case.scenario)
    if progress:
        progress.start(len(cases))
    results: dict[str, Outcome] = {}
    failed: list[str] = []

    def on_done(case: Case, outcome: Outcome) -> None:
        if not outcome.ok:
            failed.append(f"{case.run} {outcome.status} ({outcome.message})")
        else:
            results[case.run] = outcome
        if progress:
            progress.update(case.run, outcome.status)

    with engine(client, workers, scheduler) as running:
        run_cases(cases, on_done, running, run_timeout, keep_result=True)
    if failed:
        raise RecoveryFailed(f"recovery: {len(failed)} of {len(cases)} runs did not finish: {'; '.join(failed)}")
    sf = results[state.run]
    devs, rms = [], []
    for case in cases[1:]:
        of = results[case.run]
        assert of.arrays["t"].shape == sf.arrays["t"].shape, "one scenario, one log period: the same sample times"
        devs.append(np.max(np.abs(of.arrays["q"] - sf.arrays["q"]), axis=0))
        rms.append(of.metrics.steady_rms_error)
    return RecoveryResult(eps_values, np.array(devs), sf.metrics.steady_rms_error, np.array(rms), sf)
