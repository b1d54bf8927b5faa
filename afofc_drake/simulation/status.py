"""The status words of a run, defined once (a study's own words for its rows: ``studies.status.StudyStatus``). A ``RunStatus`` is a ``str`` (its value), so
that metrics.json, the CSVs and Optuna's user attributes hold the same words as before, and a status read back
from a file compares equal to its member (``RunStatus.OK == "ok"``)."""

import enum


class RunStatus(str, enum.Enum):
    OK = "ok"  # the run reached its duration
    FAILED = "failed"  # diverged, its step collapsed, Drake's integrator gave up, or an exception (its message says)
    LOST = "lost"  # it ran to its end with its tracking error past scenario.lost_error, or lost_range_share of a
    # limited joint's range: the arm is lost (a run that failed or timed out keeps that status)
    TIMEOUT = "timeout"  # stopped at its wall-clock budget: slow, not wrong
    PRUNED = "pruned"  # stopped by a study that found it hopeless (a tune's pruner or bound)
    FAULT = "fault"  # the simulated arm's driver faulted (its watchdog), braked and stopped
    STOPPED = "stopped"  # the controller process: the arm's status stopped coming
    INTERRUPTED = "interrupted"  # the controller process: Ctrl-C

    def __str__(self) -> str:  # the word itself in f-strings and CSV cells, on every Python version
        return self.value
