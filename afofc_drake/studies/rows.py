"""A study's CSV rows, one writer for every study's table: a table is a list of ``Column``s, each naming its CSV
column, the key of the flat row it reads (``Outcome.row``, ``TrialRecord.row``, or the study's own keys such as
``run``) and how it shows the value. Rows are appended one at a time as runs finish (flushed, fsynced), or written
whole, and read back."""

import csv
import dataclasses
import io
import math
import os
from collections.abc import Callable
from pathlib import Path

from afofc_drake.results.atomic import write_text_atomic


@dataclasses.dataclass(frozen=True)
class Column:
    name: str  # the CSV column
    key: str  # the key of the flat row it reads
    shown: Callable[[object], str] = str  # the value as the cell shows it


def float_repr(value) -> str:
    """A float cell, every digit kept (repr)."""
    return repr(float(value))


def per_joint(name: str, key: str, num_joints: int, shown: Callable[[object], str] = float_repr) -> list[Column]:
    """The columns ``name_q1 .. name_qN`` of the per-joint figure ``key`` (a flat row's ``key_q1 ..``)."""
    return [Column(f"{name}_q{j + 1}", f"{key}_q{j + 1}", shown) for j in range(num_joints)]


def same(*names: str) -> list[Column]:
    """Columns that show their own key's value as it is (a study's names: run, the swept fields)."""
    return [Column(name, name) for name in names]


def table_row(columns: list[Column], values: dict) -> dict[str, str]:
    """One row of the table ``columns`` from a flat row ``values``: a missing figure shows as NaN."""
    return {c.name: c.shown(values.get(c.key, math.nan)) for c in columns}


def table_text(columns: list[Column], rows: list[dict]) -> str:
    """A whole table as CSV text: the header, then each flat row of ``rows``."""
    names = [c.name for c in columns]
    return header_line(names) + "".join(_csv_line(names, table_row(columns, r)) for r in rows)


def header_line(names: list[str]) -> str:
    """A CSV header line, a name with a comma in it (a condition's, e.g. ``objective[encoder 2^17, one tick late]``)
    quoted as csv writes a value."""
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerow(names)
    return buffer.getvalue()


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

    def __init__(self, path: Path, columns: list[Column]):
        self.path, self.table, self.columns = path, columns, [c.name for c in columns]
        self.rows = read_rows(path)
        # Rewrite atomically with only complete rows (drops a half-written line left by a kill).
        header = header_line(self.columns)
        write_text_atomic(path, header + "".join(_csv_line(self.columns, r) for r in self.rows))
        self.done = {r["run"] for r in self.rows}

    def append(self, values: dict) -> None:
        """Append the row of flat ``values`` (``table_row``)."""
        row = table_row(self.table, values)
        with open(self.path, "a") as f:
            f.write(_csv_line(self.columns, row))
            f.flush()
            os.fsync(f.fileno())
        self.rows.append(row)
        self.done.add(row["run"])
