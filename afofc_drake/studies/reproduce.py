"""The paper's Section V in one command: the four paper/tuned presets and the Theorem 2 recovery on
the sweep engine, each run's folder with its report, and an index.html that reads like Section V."""

from __future__ import annotations

import html
import time
from pathlib import Path

import numpy as np

from afofc_drake.laws.joint_scale import square_wave_peak_acceleration
from afofc_drake.models.plant_config import make_loop_plant
from afofc_drake.models.robots import mass_matrix_at
from afofc_drake.pages import save_run_with_pages
from afofc_drake.pages.report import metrics_table, page, table
from afofc_drake.results.atomic import AtomicFolder
from afofc_drake.results.files import INDEX_FILE, RECOVERY_DIR, REPORT_FILE, RUNS_DIR, TRACKING_FIGURE
from afofc_drake.scenario import Scenario, load_scenario
from afofc_drake.simulation import Outcome
from afofc_drake.studies.engine import Case, RunsNotFinished, engine, run_cases
from afofc_drake.studies.progress import Progress
from afofc_drake.studies.recovery import DEFAULT_EPS, run_recovery
from afofc_drake.systems.sliding_gain import sliding_gain_matrix

PRESETS = ("paper-state-feedback", "paper-output-feedback", "tuned-state-feedback", "tuned-output-feedback")
# Every change of the tuned preset from the paper's: (field, its value in a scenario, the reason). Both columns
# are read from the presets themselves. The docs' presets page has the long form.
TUNED_CHANGES = [
    ("controller.gains.Q", lambda s: f"diag({', '.join(f'{v:g}' for v in s.controller.gains.Q)})",
     "s = B^T P e: the surface the adaptation drives to zero, steeper in e1"),
    ("fuzzy box, delta", lambda s: f"[{s.controller.fuzzy.lo:g}, {s.controller.fuzzy.hi:g}], {s.controller.fuzzy.delta:g}",
     "S1 covers joint 1's need at the reference's peak acceleration"),
    ("robust box, delta",
     lambda s: f"[{s.controller.robust.lo:g}, {s.controller.robust.hi:g}], {s.controller.robust.delta:g}",
     "S = S1 + S2 is the torque budget"),
    ("controller.fuzzy.gamma (Gd)", lambda s: f"{s.controller.fuzzy.gamma:.3g}", "learn a torque that changes within 0.5 s"),
    ("controller.robust.gamma (Gs)", lambda s: f"{s.controller.robust.gamma:.3g}",
     "theta_s reaches its bound in the first transient"),
    ("controller.robust.eps0", lambda s: f"{s.controller.robust.eps0:.3g}",
     "the robust term's boundary layer (not in the paper)"),
    ("observer.eps", lambda s: f"{s.observer.eps:.3g}", "observer poles at 1/eps, well above the loop's"),
    ("sampling", lambda s: f"{1 / s.sampling.period:g} Hz, {s.sampling.plant} plant" if s.sampling.period else
     "continuous", "a sensor is sampled: the controller and the arm on one clock, as hardware runs them"),
]


def tuned_changes(paper: Scenario, tuned: Scenario) -> list[list[str]]:
    """The table of TUNED_CHANGES with both presets' own values."""
    return [[name, value(paper), value(tuned), why] for name, value, why in TUNED_CHANGES]


def budget(s: Scenario) -> float:
    """[N m] S = S1 + S2 (eq. 17): the most torque the fuzzy controller gives on a joint."""
    return s.controller.fuzzy.torque_bound() + s.controller.robust.torque_bound()


def joint1_need(s: Scenario) -> tuple[float, float, float]:
    """(need [N m], peak q_d'' [rad/s^2], largest M_11 over q2 [kg m^2]): what joint 1 must give at the
    reference's peak acceleration, from the plant itself."""
    plant = make_loop_plant(s.plant)
    inertia = max(mass_matrix_at(plant, [s.home[0], q2])[0, 0] for q2 in np.linspace(-np.pi, np.pi, 361))
    acceleration = float(square_wave_peak_acceleration(s.reference.amplitude, s.reference.wn)[0])
    return inertia * acceleration, acceleration, inertia


def sliding_surface(s: Scenario) -> tuple[float, float]:
    """(c1, c2) of joint 1's s = c1 e1 + c2 e2 (s = phi_g0 B^T P e)."""
    g = s.controller.gains
    row = sliding_gain_matrix(np.diag(g.KP), np.diag(g.KD), np.diag(g.Q), g.phi_g0)[0]
    return float(row[0]), float(row[s.num_joints])


def _figure(run: str, caption: str) -> str:
    src = f"{RUNS_DIR}/{run}/{TRACKING_FIGURE}"
    return (f"<figure><img src=\"{src}\" alt=\"{html.escape(run)}\"><figcaption>{html.escape(caption)} "
            f"(<a href=\"{RUNS_DIR}/{run}/{REPORT_FILE}\">report, replay and scenario</a>)</figcaption></figure>")


def index_page(results: dict, recovery, wall: float) -> str:
    """index.html: Section V as measured."""
    psf, pof = results["paper-state-feedback"].metrics, results["paper-output-feedback"].metrics
    tof = results["tuned-output-feedback"].metrics
    paper, tuned = results["paper-output-feedback"].scenario, results["tuned-output-feedback"].scenario
    S, c = budget(paper), paper.controller
    need, acceleration, inertia = joint1_need(paper)
    c1, c2 = sliding_surface(paper)
    rec_rows = [[e, *[float(v) for v in dev]] for e, dev in zip(recovery.eps, recovery.max_deviation)]
    slopes = ", ".join(f"{v:.2f}" for v in recovery.loglog_slope())
    parts = [
        ("<p>The adaptive fuzzy output-feedback controller of the paper, as Drake block diagrams around a "
        "MultibodyPlant arm: the paper's Section V, run again and measured. Made by "
        f"<code>afofc reproduce</code> in {wall:.0f} s. Every number on this page comes from the runs linked below.</p>"),
        "<h2>Section V, the paper's parameters</h2>",
        (f"<p>The 2-DOF arm ({html.escape(str(paper.plant))}), a square wave of period {paper.reference.period:g} s "
         f"and amplitude {paper.reference.amplitude[0]:g} rad through a critically damped filter "
         f"(wn = {paper.reference.wn:g} rad/s), KP = {c.gains.KP[0]:g}, KD = {c.gains.KD[0]:g}, Q = "
         f"diag({', '.join(f'{v:g}' for v in c.gains.Q)}), Gd = {c.fuzzy.gamma:g}, Gs = {c.robust.gamma:g}, boxes "
         f"[{c.fuzzy.lo:g}, {c.fuzzy.hi:g}], H1 = diag({', '.join(f'{v:g}' for v in paper.observer.H1)}), "
         f"H2 = diag({', '.join(f'{v:g}' for v in paper.observer.H2)}), eps = {paper.observer.eps:g}.</p>"),
        "<h3>Fig. 1: Theorem 1, state feedback</h3>", _figure("paper-state-feedback", "paper preset, state feedback"),
        metrics_table(psf),
        "<h3>Fig. 2: Theorem 2, output feedback (high-gain observer)</h3>",
        _figure("paper-output-feedback", "paper preset, output feedback"), metrics_table(pof),
        "<h3>Why it tracks badly</h3>",
        (f"<p class=\"note\">The consequent box [{c.fuzzy.lo:g}, {c.fuzzy.hi:g}] bounds |tau_d| by "
         f"{c.fuzzy.torque_bound():.1f} N m and theta_s's box bounds |tau_s| by {c.robust.torque_bound():.1f} N m, so "
         f"the controller can never give more than S = {S:.1f} N m (measured peak: {max(pof.peak_torque):.1f} "
         f"N m). Joint 1 needs about {need:.0f} N m at the reference's peak acceleration ({acceleration:.3g} rad/s^2 "
         f"against an inertia up to {inertia:.3g} kg m^2). The sliding variable s = B^T P e = {c1:.2g} e1 + "
         f"{c2:.2g} e2 also has a slope of only {c1 / c2:.2g} 1/s. So the paper preset tracks joint 1 to "
         f"{pof.steady_rms_error[0]:.2f} rad steady RMS, not to the figures the paper prints. It is reported as "
         "it is, not tuned.</p>"),
        "<h2>The tuned preset: same structure, model-free</h2>",
        table(["parameter", "paper", "tuned", "why"], tuned_changes(paper, tuned)),
        _figure("tuned-state-feedback", "tuned preset, state feedback"),
        _figure("tuned-output-feedback", "tuned preset, output feedback"), metrics_table(tof),
        (f"<p>Under output feedback the tuned preset tracks to {max(tof.steady_rms_error):.4f} rad steady RMS "
         f"with |tau| &le; {max(tof.peak_torque):.0f} N m, within its budget S = {budget(tuned):.0f} N m. Its gains "
         "were found by <code>afofc tune specs/tune/two-link-robust.yaml</code> for the worst of the nominal case and "
         "three sensor errors (a 4096-count encoder, 1e-3 rad noise, a 1 ms delay), on the controller's 1 kHz clock. "
         "<code>tuned-nominal-output-feedback</code>, tuned for the nominal case alone, tracks it closer and "
         "amplifies sensor error (docs: presets).</p>"),
        "<h2>Theorem 2, measured: output feedback recovers state feedback as eps &rarr; 0</h2>",
        table(["eps [s]", *[f"max |q{j + 1}_OF - q{j + 1}_SF| [rad]" for j in range(recovery.max_deviation.shape[1])]],
              rec_rows),
        (f"<p>Fitted log-log slope per joint: {slopes}. "
        f"(<a href=\"{RECOVERY_DIR}/report.html\">recovery report</a>)</p>"),
        f"<img src=\"{RECOVERY_DIR}/recovery.png\" alt=\"recovery\">",
        "<h2>Every run</h2><ul>" + "".join(
            f"<li><a href=\"{RUNS_DIR}/{name}/{REPORT_FILE}\">{name}</a>: status {html.escape(r.status)}, "
            f"steady RMS {', '.join(f'{v:.3g}' for v in r.metrics.steady_rms_error)} rad</li>"
            for name, r in results.items()) + "</ul>",
    ]
    return page("Adaptive fuzzy output-feedback control of a robot arm: Section V, reproduced", "\n".join(parts))


def run_reproduce(folder, workers: int | None = None, scheduler: str | None = None,
                  progress: Progress | None = None) -> Path:
    """Run the four presets and the recovery; write runs/, recovery/ and index.html into ``folder`` atomically."""
    start = time.perf_counter()
    cases = [Case(name, {}, load_scenario(name)) for name in PRESETS]  # every preset validated first
    results = {}
    with engine(None, workers, scheduler) as client, AtomicFolder(folder) as tmp:
        def on_done(case: Case, outcome: Outcome) -> None:
            if outcome.scenario is None:  # no run at all (an exception before it, a lost worker)
                raise RunsNotFinished(f"reproduce: {case.run} failed: {outcome.message}")
            save_run_with_pages(outcome, tmp / RUNS_DIR / case.run)
            results[case.run] = outcome
            if progress:
                progress.update(case.run, outcome.status)

        if progress:
            progress.start(len(cases))
        run_cases(cases, on_done, client, keep_result=True)
        if progress:
            progress.say(f"recovery: {len(DEFAULT_EPS) + 1} runs")
        recovery = run_recovery(load_scenario("paper-output-feedback"), DEFAULT_EPS, client=client, progress=progress)
        recovery.save(tmp / RECOVERY_DIR)
        results = {name: results[name] for name in PRESETS}
        (tmp / INDEX_FILE).write_text(index_page(results, recovery, time.perf_counter() - start))
    return Path(folder)
