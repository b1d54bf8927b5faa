"""`afofc bench` end to end on a real dask LocalCluster: a tiny bench (2 arms x 2 cases, short runs) through the
CLI writes its rows, summary, failures and page; a second call runs nothing new; a row's replay command
reproduces its numbers."""

import json
import shlex

import pytest

from afofc_drake.cli import main
from afofc_drake.results.files import (
    BENCH_CSV,
    BENCH_FAILURES,
    BENCH_SUMMARY_CSV,
    BENCH_SUMMARY_MD,
    METRICS_FILE,
    REPORT_FILE,
)
from afofc_drake.simulation import Metrics, Outcome, RunStatus
from afofc_drake.studies.bench import judge
from afofc_drake.studies.rows import read_rows

TINY = """
duration: 1.5
steady_start: 0.75
arms:
  - {name: ur5, plant: !LibraryRobot {name: ur5}, payload: 5.0}
  - {name: so100, plant: !UrdfArm {file: so_arm_description/urdf/so100.urdf}, payload: 0.2}
controllers:
  fuzzy: {base: arm-sines-output-feedback}
sensors:
  ideal: []
cases: {count: 2, seed: 1, sines: {frequency: [1.4, 2.0]}, waypoints: {moves: 1, move_time: [0.5, 0.7]}}
"""


@pytest.mark.slow
def test_a_tiny_bench_runs_resumes_and_replays(tmp_path, capsys):
    spec, out = tmp_path / "tiny.yaml", tmp_path / "bench"
    spec.write_text(TINY)
    assert main(["bench", str(spec), "--out", str(out), "--check"]) == 0
    assert "would run 4 runs" in capsys.readouterr().out and not out.exists()
    assert main(["bench", str(spec), "--out", str(out), "--workers", "2"]) == 0
    rows = read_rows(out / BENCH_CSV)
    assert sorted(r["run"] for r in rows) == sorted(f"{arm}/fuzzy/ideal/none/{k:03d}" for arm in ("ur5", "so100")
                                                    for k in range(2))
    for name in (BENCH_SUMMARY_CSV, BENCH_SUMMARY_MD, BENCH_FAILURES, REPORT_FILE, "success.png", "rms.png"):
        assert (out / name).is_file(), name
    assert "runs per minute" in (out / BENCH_SUMMARY_MD).read_text()
    capsys.readouterr()

    assert main(["bench", str(spec), "--out", str(out)]) == 0  # nothing missing: no cluster, nothing runs
    assert "4 already done, 0 this call" in capsys.readouterr().out
    assert read_rows(out / BENCH_CSV) == rows

    row = next(r for r in rows if r["status"] == RunStatus.OK)
    words = shlex.split(row["replay"])
    assert words[:2] == ["afofc", "run"]
    words[words.index("--out") + 1] = str(tmp_path / "replay")
    assert main(words[1:]) == 0
    metrics = json.loads((tmp_path / "replay" / METRICS_FILE).read_text())
    judged = judge(Outcome(None, RunStatus(metrics["status"]), "", Metrics.from_dict(metrics)), 0.01, 0.05)
    assert str(judged.reason) == row["reason"]
    for key in ("steady_rms", "chatter", "rate_ratio"):
        assert getattr(judged, key) == pytest.approx(float(row[key]), rel=1e-5), key
