"""A tune folder's page: report.html with the best trial, Optuna's optimisation history (the base trial dashed) and
the objective against each parameter, and the trials as a table, the best first."""

import csv
import io
import math
import warnings
from pathlib import Path

from afofc_drake.pages.report import csv_page, write_page
from afofc_drake.results.files import REPORT_FILE, TUNE_BEST, TUNE_CSV, TUNE_HISTORY, TUNE_SLICE, TUNE_SPEC
from afofc_drake.simulation.status import RunStatus


def write_tune_page(study, num_parameters: int, folder: Path, best, base_value: float) -> Path:
    """report.html of a tune ``folder``: the ``best`` trial (an Optuna trial, None while there is none), the
    optimisation history with the base trial's objective ``base_value`` [rad] (inf: infeasible, NaN: none), the
    objective against each of the ``num_parameters`` searched parameters, the rows of its trials.csv."""
    import matplotlib.pyplot as plt  # Optuna's plots draw with pyplot (headless: its default backend is Agg)
    import optuna.visualization.matplotlib as ovm

    figures = []
    completed = [t for t in study.trials if t.value is not None]
    if completed:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # Optuna's matplotlib plots are marked experimental
            ax = ovm.plot_optimization_history(study)
            if math.isfinite(base_value):
                ax.axhline(base_value, color="0.3", linestyle="--", label=f"the base (trial 0): {base_value:.3g}")
                ax.legend()
            plt.gcf().set_size_inches(8, 4.5)
            plt.tight_layout()
            plt.savefig(folder / TUNE_HISTORY, dpi=110)
            plt.close("all")
            ovm.plot_slice(study)
            plt.gcf().set_size_inches(max(4.0 * num_parameters, 6.0), 4.0)
            plt.tight_layout()
            plt.savefig(folder / TUNE_SLICE, dpi=110)
            plt.close("all")
        figures = [TUNE_HISTORY, TUNE_SLICE]
    summary = (f"best: trial {best.number}, worst joint's steady RMS error {best.value:.4g} rad; its scenario: "
               f"<a href=\"{TUNE_BEST}\">{TUNE_BEST}</a>") if best else "no feasible trial yet"
    intro = (f"{summary}; the base scenario, trial 0 (dashed in the history): {base_value:.4g} rad. "
             "Objective: the worst joint's steady RMS error, minimised; failed and infeasible trials are "
             f"rows with their reason. The spec: <a href=\"{TUNE_SPEC}\">{TUNE_SPEC}</a>; the rows: "
             f"<a href=\"{TUNE_CSV}\">{TUNE_CSV}</a>.")
    return write_page(folder / REPORT_FILE, csv_page(f"afofc tune: {folder.name}", intro,
                                                     trials_page_csv((folder / TUNE_CSV).read_text()), figures))


def trials_page_csv(text: str, reason_chars: int = 60) -> str:
    """trials.csv as the report shows it: the best trials first (feasible, by objective), then the rest by
    number; numbers to 3 significant digits, reasons cut to ``reason_chars``, peak torques left to the file."""
    rows = list(csv.DictReader(io.StringIO(text)))
    if not rows:
        return text
    columns = [c for c in rows[0] if not c.startswith("peak_torque_q")]

    def rank(row):
        ok = row["status"] == RunStatus.OK and row["objective"] not in ("", "nan")
        return (0, float(row["objective"]), int(row["trial"])) if ok else (1, 0.0, int(row["trial"]))

    def shown(column, value):
        if column in ("trial", "status", "pruned_at_period"):
            return value
        if column == "reason":
            return value if len(value) <= reason_chars else value[: reason_chars - 3] + "..."
        try:
            return f"{float(value):.3g}"
        except ValueError:
            return value

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    for row in sorted(rows, key=rank):
        writer.writerow([shown(c, row[c]) for c in columns])
    return buffer.getvalue()
