"""The status words a study gives its rows beyond a run's own (``simulation.RunStatus``): a tune's trial over a
limit, a run a study never let finish, a row whose controller or condition cannot apply. A ``str`` as RunStatus
is, so that the CSVs and Optuna's user attributes hold the same words as before."""

import enum

from afofc_drake.simulation.status import RunStatus


class StudyStatus(str, enum.Enum):
    CANCELLED = "cancelled"  # a tune's run never finished: its trial was pruned or stopped first
    INFEASIBLE = "infeasible"  # a tune's trial that finished over an effort, torque or smoothness limit
    NOT_APPLICABLE = "n/a"  # a compare or bench row whose controller or condition cannot apply to the arm

    def __str__(self) -> str:
        return self.value


def row_status(word: str) -> RunStatus | StudyStatus:
    """The member a status word read back from a study's file names, a run's or a study's; ValueError for a word
    that is neither."""
    try:
        return RunStatus(word)
    except ValueError:
        return StudyStatus(word)
