"""A study's CSV rows: appended one at a time as runs finish (flushed, fsynced), read back whole."""

import csv
import io
import os
from pathlib import Path

from afofc_drake.results.atomic import write_text_atomic


def _csv_line(columns: list[str], row: dict) -> str:
    buffer = io.StringIO()
    csv.DictWriter(buffer, columns, lineterminator="\n").writerow(row)
    return buffer.getvalue()


def read_rows(path) -> list[dict]:
    """The complete rows of a study's CSV (a line cut off by a kill is dropped)."""
    path = Path(path)
    if not path.is_file():
        return []
    text = path.read_text()
    lines = text.splitlines(keepends=True)
    if lines and not lines[-1].endswith("\n"):
        lines = lines[:-1]
    reader = csv.DictReader(io.StringIO("".join(lines)))
    return [row for row in reader if row.get("wall_time_s") not in (None, "")]


class RowFile:
    """A study's CSV, appended a row at a time (flushed and fsynced) as runs finish, repaired of a cut-off last
    line: a study killed half way keeps every finished row, and ``done`` says which runs (its "run" column) to
    skip."""

    def __init__(self, path: Path, columns: list[str]):
        self.path, self.columns = path, columns
        self.rows = read_rows(path)
        # Rewrite atomically with only complete rows (drops a half-written line left by a kill).
        header = ",".join(columns) + "\n"  # column names are dotted fields and plain words: no quoting
        write_text_atomic(path, header + "".join(_csv_line(columns, r) for r in self.rows))
        self.done = {r["run"] for r in self.rows}

    def append(self, row: dict) -> None:
        with open(self.path, "a") as f:
            f.write(_csv_line(self.columns, row))
            f.flush()
            os.fsync(f.fileno())
        self.rows.append(row)
        self.done.add(row["run"])


def joint_values(metrics: dict, key: str, n: int) -> list[float]:
    """``metrics[key]`` as n floats, NaN where a failed run has none."""
    values = list(metrics.get(key, [])) + [float("nan")] * n
    return [float(v) for v in values[:n]]
