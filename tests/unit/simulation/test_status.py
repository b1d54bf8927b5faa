"""The status words are defined once, as str values: files hold the same words, and a word read back is its
member."""

import csv
import io
import json

from afofc_drake.simulation import RunStatus


def test_a_status_writes_as_its_word_and_reads_back_as_its_member():
    for status in RunStatus:
        assert json.loads(json.dumps({"status": status}))["status"] == status.value
        buffer = io.StringIO()
        csv.DictWriter(buffer, ["status"], lineterminator="\n").writerow({"status": status})
        assert buffer.getvalue() == f"{status.value}\n" and f"{status}" == str(status) == status.value
        assert RunStatus(status.value) is status and status == status.value
    assert [s.value for s in RunStatus] == ["ok", "failed", "lost", "timeout", "pruned", "fault", "stopped",
                                          "interrupted"]
