"""A study's own status words (``studies.status``) beside a run's: written as their words, read back as members."""

import csv
import io

import pytest

from afofc_drake.simulation import RunStatus
from afofc_drake.studies.status import StudyStatus, row_status


def test_a_study_status_writes_as_its_word_and_a_word_reads_back_as_its_member():
    assert [s.value for s in StudyStatus] == ["cancelled", "infeasible", "n/a"]
    assert not {s.value for s in StudyStatus} & {s.value for s in RunStatus}  # no word means two things
    for status in [*RunStatus, *StudyStatus]:
        buffer = io.StringIO()
        csv.DictWriter(buffer, ["status"], lineterminator="\n").writerow({"status": status})
        assert buffer.getvalue() == f"{status.value}\n" and row_status(status.value) is status
    with pytest.raises(ValueError):
        row_status("finished")
