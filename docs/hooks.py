"""mkdocs hook: fills ``<!-- results: KIND PATH -->`` markers with tables made from the result files under
``docs/results/`` by ``afofc_drake.pages.tables`` (``docs/refresh_results.py`` rewrites those files).

KIND is ``runs`` (a folder of run folders), ``arms`` (run folders with the command that made each),
``tunes`` (tune folders), ``conditions`` (a tune over conditions: its base and best trials), ``sweep`` (a sweep's rows), ``pruning`` (bench_pruning.py's results), ``timings`` (the wall times of the studies below PATH), ``recovery`` (a
recovery.csv) or ``include`` (a generated
markdown file, such as compare.md, put in as it is). A missing file fails the build.

``<!-- fields: scenario -->`` is the table of every scenario field, read from the dataclasses themselves, and
``<!-- cell: FILE | CONTROLLER | CONDITION -->`` one cell of a compare.csv, for a figure quoted in prose (its worst
joint's steady RMS error; ``<!-- cell: FILE | CONTROLLER | CONDITION | chatter -->``, ``| tv`` or ``| rate`` its
chatter share, torque total variation per second or largest torque rate)."""

import re
from pathlib import Path

from afofc_drake.pages.tables import (
    arms_markdown,
    compare_cell,
    pruning_markdown,
    recovery_markdown,
    runs_markdown,
    scenario_fields_markdown,
    sweep_markdown,
    timings_markdown,
    tune_conditions_markdown,
    tunes_markdown,
)

MARKER = re.compile(r"<!-- results: (\w+) (\S+) -->")
CELL = re.compile(r"<!-- cell: (\S+) \| ([^|]+?) \| ([^|]+?)(?: \| (\w+))? -->")
RESULTS = Path(__file__).parent / "results"


def _table(match: re.Match) -> str:
    kind, path = match.group(1), RESULTS / match.group(2)
    if kind == "runs":
        return runs_markdown(path)
    if kind == "arms":
        return arms_markdown(path)
    if kind == "tunes":
        return tunes_markdown(path)
    if kind == "pruning":
        return pruning_markdown(path)
    if kind == "sweep":
        return sweep_markdown(path)
    if kind == "conditions":
        return tune_conditions_markdown(path)
    if kind == "recovery":
        return recovery_markdown(path)
    if kind == "timings":
        return timings_markdown(path)
    if kind == "include":
        return path.read_text()
    raise ValueError(f"unknown results marker kind {kind!r} (runs, recovery, include)")


def on_page_markdown(markdown, page, config, files):
    markdown = markdown.replace("<!-- fields: scenario -->", scenario_fields_markdown())
    markdown = CELL.sub(lambda m: compare_cell(RESULTS / m.group(1), m.group(2).strip(), m.group(3).strip(),
                                               m.group(4) or "rms"), markdown)
    return MARKER.sub(_table, markdown)
