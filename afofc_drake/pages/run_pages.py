"""The pages of a saved run folder: the figures, the Meshcat replay and report.html, beside the data."""

from __future__ import annotations

from pathlib import Path

from afofc_drake.pages.plots import plot_errors, plot_frame_path, plot_torque_smoothness, plot_tracking
from afofc_drake.pages.replay import write_replay
from afofc_drake.pages.report import run_report, write_page
from afofc_drake.results import AtomicFolder
from afofc_drake.results.files import (
    ERRORS_FIGURE,
    FRAME_FIGURE,
    REPLAY_FILE,
    REPORT_FILE,
    TORQUE_FIGURE,
    TRACKING_FIGURE,
)
from afofc_drake.results.folder import write_result_files
from afofc_drake.simulation import Outcome


def write_run_pages(result: Outcome, folder, replay: bool = True) -> Path:
    """Write tracking.png, errors.png, torque.png (where the run reached its steady window), (a task-space run)
    frame_path.png, (``replay``) replay.html and report.html into ``folder``, which ``results.save_result`` wrote.
    A run that failed at once has nothing to draw: its report alone."""
    folder = Path(folder)
    figures, replay_file = [], None
    if result.arrays["t"].size > 1:
        plot_tracking(result, folder / TRACKING_FIGURE)
        plot_errors(result, folder / ERRORS_FIGURE)
        figures = [TRACKING_FIGURE, ERRORS_FIGURE]
        if (result.metrics.t_end or 0.0) > result.scenario.steady_start:  # a steady window to look at
            plot_torque_smoothness(result, folder / TORQUE_FIGURE)
            figures.append(TORQUE_FIGURE)
        if "frame_position" in result.arrays:  # a task-space run
            figures.append(plot_frame_path(result, folder / FRAME_FIGURE).name)
        if replay:
            replay_file = write_replay(result, folder / REPLAY_FILE).name
    return write_page(folder / REPORT_FILE, run_report(result, figures, replay_file))


def save_run_with_pages(result: Outcome, folder, replay: bool = True) -> Path:
    """The complete folder that ``afofc run`` writes: the data (``results``), then the pages, renamed into place
    together, so that a failure in either leaves no folder, or the old one as it was."""
    with AtomicFolder(folder) as tmp:
        write_result_files(result, tmp)
        write_run_pages(result, tmp, replay=replay)
    return Path(folder)
