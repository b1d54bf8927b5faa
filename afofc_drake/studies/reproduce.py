"""The paper's Section V in one command: the four paper/tuned presets and the Theorem 2 recovery on
the sweep engine, each run's folder with its report, and an index.html that reads like Section V."""

from __future__ import annotations

import html
import time
from pathlib import Path

from afofc_drake.pages import save_run_with_pages
from afofc_drake.pages.report import metrics_table, page, table
from afofc_drake.results.atomic import AtomicFolder
from afofc_drake.results.files import INDEX_FILE, RECOVERY_DIR, REPORT_FILE, RUNS_DIR, TRACKING_FIGURE
from afofc_drake.scenario import Scenario, load_scenario
from afofc_drake.studies.engine import Case, engine, run_cases
from afofc_drake.studies.recovery import DEFAULT_EPS, run_recovery

PRESETS = ("paper-state-feedback", "paper-output-feedback", "tuned-state-feedback", "tuned-output-feedback")

# Every change of the tuned preset from the paper's: (field, the paper's value, the tuned value read from the
# preset itself, the reason). The docs' presets page has the long form.
TUNED_CHANGES = [
    ("gains.Q", "I", lambda s: f"diag({', '.join(f'{v:g}' for v in s.gains.Q)})",
     "s = B^T P e: the surface the adaptation drives to zero, steeper in e1"),
    ("fuzzy box, delta", "[-10, 10], 0.1", lambda s: f"[{s.fuzzy.lo:g}, {s.fuzzy.hi:g}], {s.fuzzy.delta:g}",
     "S1 covers joint 1's need of about 160 N m"),
    ("robust box, delta", "[-10, 10], 0.1", lambda s: f"[{s.robust.lo:g}, {s.robust.hi:g}], {s.robust.delta:g}",
     "S = S1 + S2 is the torque budget"),
    ("fuzzy.gamma (Gd)", "3000", lambda s: f"{s.fuzzy.gamma:.3g}", "learn a torque that changes within 0.5 s"),
    ("robust.gamma (Gs)", "3000", lambda s: f"{s.robust.gamma:.3g}", "theta_s reaches its bound in the first transient"),
    ("robust.eps0", "0.001 (not in the paper)", lambda s: f"{s.robust.eps0:.3g}", "the robust term's boundary layer"),
    ("observer.eps", "0.01", lambda s: f"{s.observer.eps:.3g}", "observer poles at 1/eps, well above the loop's"),
]


def tuned_changes(tuned: Scenario) -> list[list[str]]:
    """The table of TUNED_CHANGES with the tuned preset's own values."""
    return [[name, paper, value(tuned), why] for name, paper, value, why in TUNED_CHANGES]


def _figure(run: str, caption: str) -> str:
    src = f"{RUNS_DIR}/{run}/{TRACKING_FIGURE}"
    return (f"<figure><img src=\"{src}\" alt=\"{html.escape(run)}\"><figcaption>{html.escape(caption)} "
            f"(<a href=\"{RUNS_DIR}/{run}/{REPORT_FILE}\">report, replay and scenario</a>)</figcaption></figure>")


def index_page(results: dict, recovery, wall: float) -> str:
    """index.html: Section V as measured."""
    psf, pof = results["paper-state-feedback"].metrics, results["paper-output-feedback"].metrics
    tof = results["tuned-output-feedback"].metrics
    paper = results["paper-output-feedback"].scenario
    S = paper.fuzzy.torque_bound() + paper.robust.torque_bound()
    rec_rows = [[e, *[float(v) for v in dev]] for e, dev in zip(recovery.eps, recovery.max_deviation)]
    slopes = ", ".join(f"{v:.2f}" for v in recovery.loglog_slope())
    parts = [
        ("<p>The adaptive fuzzy output-feedback controller of the paper, as Drake block diagrams around a "
        "MultibodyPlant arm: the paper's Section V, run again and measured. Made by "
        f"<code>afofc reproduce</code> in {wall:.0f} s. Every number on this page comes from the runs linked below.</p>"),
        "<h2>Section V, the paper's parameters</h2>",
        ("<p>The 2-DOF horizontal arm (t1 = t2 = 4), a square wave of period 8 s and amplitude 1 rad through a "
        "critically damped filter (wn = 2 rad/s), KP = 150, KD = 120, Q = I, Gd = Gs = 3000, boxes [-10, 10], "
        "H1 = H2 = I, eps = 0.01.</p>"),
        "<h3>Fig. 1: Theorem 1, state feedback</h3>", _figure("paper-state-feedback", "paper preset, state feedback"),
        metrics_table(psf),
        "<h3>Fig. 2: Theorem 2, output feedback (high-gain observer)</h3>",
        _figure("paper-output-feedback", "paper preset, output feedback"), metrics_table(pof),
        "<h3>Why it tracks badly</h3>",
        (f"<p class=\"note\">The consequent box [-10, 10] bounds |tau_d| by {paper.fuzzy.torque_bound():.1f} N m and "
        f"theta_s's box bounds |tau_s| by {paper.robust.torque_bound():.1f} N m, so the controller can never give more "
        f"than S = {S:.1f} N m (measured peak: {max(pof['peak_torque']):.1f} N m). Joint 1 needs about 160 N m at the "
        "reference's peak acceleration (8 rad/s^2 against an inertia up to 20 kg m^2). With Q = I the sliding "
        "variable s = B^T P e = 0.0033 e1 + 0.0042 e2 also has a slope of only 0.79 1/s. So the paper preset "
        f"tracks joint 1 to {pof['steady_rms_error'][0]:.2f} rad steady RMS, not to the figures the paper prints. "
        "It is reported as it is, not tuned.</p>"),
        "<h2>The tuned preset: same structure, model-free</h2>",
        table(["parameter", "paper", "tuned", "why"], tuned_changes(results["tuned-output-feedback"].scenario)),
        _figure("tuned-state-feedback", "tuned preset, state feedback"),
        _figure("tuned-output-feedback", "tuned preset, output feedback"), metrics_table(tof),
        (f"<p>Under output feedback the tuned preset tracks to {max(tof['steady_rms_error']):.4f} rad steady RMS "
        f"with |tau| &le; {max(tof['peak_torque']):.0f} N m (target: 0.002 rad within 250 N m; the gains found by "
        "<code>afofc tune</code>).</p>"),
        "<h2>Theorem 2, measured: output feedback recovers state feedback as eps &rarr; 0</h2>",
        table(["eps [s]", *[f"max |q{j + 1}_OF - q{j + 1}_SF| [rad]" for j in range(recovery.max_deviation.shape[1])]],
              rec_rows),
        (f"<p>Fitted log-log slope per joint: {slopes}. "
        f"(<a href=\"{RECOVERY_DIR}/report.html\">recovery report</a>)</p>"),
        f"<img src=\"{RECOVERY_DIR}/recovery.png\" alt=\"recovery\">",
        "<h2>Every run</h2><ul>" + "".join(
            f"<li><a href=\"{RUNS_DIR}/{name}/{REPORT_FILE}\">{name}</a>: status {html.escape(r.metrics['status'])}, "
            f"steady RMS {', '.join(f'{v:.3g}' for v in r.metrics['steady_rms_error'])} rad</li>"
            for name, r in results.items()) + "</ul>",
    ]
    return page("Adaptive fuzzy output-feedback control of a robot arm: Section V, reproduced", "\n".join(parts))


def run_reproduce(folder, workers: int | None = None, scheduler: str | None = None, progress=None) -> Path:
    """Run the four presets and the recovery; write runs/, recovery/ and index.html into ``folder`` atomically."""
    say = progress or (lambda _msg: None)
    start = time.perf_counter()
    cases = [Case(name, {}, load_scenario(name)) for name in PRESETS]  # every preset validated first
    results = {}
    with engine(None, workers, scheduler) as client, AtomicFolder(folder) as tmp:
        def on_done(case, outcome):
            result = outcome["result"]
            if result is None:
                raise RuntimeError(f"reproduce: {case.run} failed: {outcome['metrics'].get('message')}")
            save_run_with_pages(result, tmp / RUNS_DIR / case.run)
            results[case.run] = result
            say(f"[{len(results)}/{len(cases)}] {case.run}: {result.metrics['status']}")

        run_cases(cases, on_done, client, keep_result=True)
        say(f"recovery: {len(DEFAULT_EPS) + 1} runs")
        recovery = run_recovery(load_scenario("paper-output-feedback"), DEFAULT_EPS, client=client)
        recovery.save(tmp / RECOVERY_DIR)
        results = {name: results[name] for name in PRESETS}
        (tmp / INDEX_FILE).write_text(index_page(results, recovery, time.perf_counter() - start))
    return Path(folder)
