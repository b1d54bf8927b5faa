"""mkdocs hook: fills ``<!-- results: KIND PATH -->`` markers with tables made from the result files under
``docs/results/`` by ``afofc_drake.pages.tables`` (``docs/refresh_results.py`` rewrites those files).

KIND is ``runs`` (a folder of run folders), ``arms`` (run folders with the command that made each),
``tunes`` (tune folders), ``recovery`` (a recovery.csv) or ``include`` (a generated
markdown file, such as compare.md, put in as it is). A missing file fails the build."""

import re
from pathlib import Path

from afofc_drake.pages.tables import arms_markdown, recovery_markdown, runs_markdown, tunes_markdown

MARKER = re.compile(r"<!-- results: (\w+) (\S+) -->")
RESULTS = Path(__file__).parent / "results"


def _table(match: re.Match) -> str:
    kind, path = match.group(1), RESULTS / match.group(2)
    if kind == "runs":
        return runs_markdown(path)
    if kind == "arms":
        return arms_markdown(path)
    if kind == "tunes":
        return tunes_markdown(path)
    if kind == "recovery":
        return recovery_markdown(path)
    if kind == "include":
        return path.read_text()
    raise ValueError(f"unknown results marker kind {kind!r} (runs, recovery, include)")


def on_page_markdown(markdown, page, config, files):
    return MARKER.sub(_table, markdown)
