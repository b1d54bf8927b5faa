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


def test_a_joint_with_limits_is_lost_past_its_share_of_the_range_and_one_without_at_lost_error():
    """``lost_bounds``: min(lost_error, share x range) where the joint has limits; the same arm's error of 1.9 rad is
    lost on a 3.5 rad joint, not on an unlimited one, and a share of 0 keeps lost_error everywhere."""
    import numpy as np

    from afofc_drake.simulation.metrics import lost_bounds, lost_joints

    lower, upper = np.array([-1.75, -np.inf, -10.0]), np.array([1.75, np.inf, 10.0])
    bounds = lost_bounds(3.0, lower, upper, 0.5)
    np.testing.assert_array_equal(bounds, [1.75, 3.0, 3.0])
    assert lost_bounds(3.0, lower, upper, 0.0) == 3.0
    t = np.linspace(0.0, 1.0, 11)
    q_d = np.zeros((11, 3))
    q = np.zeros((11, 3))
    q[6:, :] = 1.9  # every joint 1.9 rad off from t = 0.6 s
    arrays = {"t": t, "q_desired": q_d, "q": q}
    [(joint, worst, at, bound)] = lost_joints(arrays, bounds)
    assert (joint, worst, bound) == (0, 1.9, 1.75) and at == t[6]
    assert lost_joints(arrays, 3.0) == []
