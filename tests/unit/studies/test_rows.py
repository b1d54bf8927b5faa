"""One writer for every study's table: columns from a flat row, appended as runs finish, a cut-off line repaired."""

import math

from afofc_drake.simulation import Metrics, Outcome, RunStatus
from afofc_drake.studies.rows import Column, RowFile, float_repr, per_joint, read_rows, same, table_row, table_text


def test_a_table_takes_its_cells_from_the_flat_row_a_missing_figure_as_nan():
    columns = [*same("run", "status"), *per_joint("steady_rms", "steady_rms_error", 2),
               Column("wall_time_s", "wall_time_s", "{:.3g}".format)]
    outcome = Outcome(None, RunStatus.OK, metrics=Metrics(steady_rms_error=[0.1]), wall_time_s=1.23456)
    row = table_row(columns, {"run": "run-0000", **outcome.row(2)})
    assert row == {"run": "run-0000", "status": "ok", "steady_rms_q1": "0.1", "steady_rms_q2": "nan",
                   "wall_time_s": "1.23"}
    assert float_repr(math.pi) == repr(math.pi)  # every digit kept
    assert table_text(columns, []) == "run,status,steady_rms_q1,steady_rms_q2,wall_time_s\n"


def test_a_row_file_keeps_its_finished_rows_and_drops_a_line_cut_off_by_a_kill(tmp_path):
    columns = [*same("run", "message"), Column("wall_time_s", "wall_time_s", float_repr)]
    path = tmp_path / "rows.csv"
    rows = RowFile(path, columns)
    rows.append({"run": "a", "message": "with, a comma", "wall_time_s": 1.5})
    with open(path, "a") as f:
        f.write("b,half a li")  # a kill mid-line
    again = RowFile(path, columns)
    assert again.done == {"a"} and read_rows(path) == [{"run": "a", "message": "with, a comma", "wall_time_s": "1.5"}]


def test_a_column_named_with_a_comma_reads_back_as_one_column(tmp_path):
    """A tune's condition names a column (``objective[NAME]``), and a name may hold a comma."""
    columns = [*same("run", "objective[encoder 2^17, one tick late]"), Column("wall_time_s", "wall_time_s", float_repr)]
    text = table_text(columns, [{"run": "a", "objective[encoder 2^17, one tick late]": 0.5, "wall_time_s": 1.0}])
    path = tmp_path / "rows.csv"
    path.write_text(text)
    assert read_rows(path) == [{"run": "a", "objective[encoder 2^17, one tick late]": "0.5", "wall_time_s": "1.0"}]
