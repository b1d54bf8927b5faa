"""Every figure the pages quote in prose holds to its result file: each ``NUMBER<!-- quote: FILE ... -->`` of the
README and docs/**/*.md reads its file under docs/results/ and its key, and the page's number must be that value
to the digits the page writes (docs/hooks.py, which also fails the strict docs build). No simulation runs."""

import importlib.util
import json
import re
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]


def _hooks():
    spec = importlib.util.spec_from_file_location("docs_hooks", ROOT / "docs" / "hooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


hooks = _hooks()
QUOTED = [(page, m) for page in PAGES for m in hooks.QUOTE.finditer(page.read_text())]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_quoted_figure_is_its_files(page):
    assert hooks.check_quotes(page.read_text()) == [], page.name


def test_the_pages_quote_their_figures():
    # A cell (<!-- cell: ... -->) is written by the build itself, so it holds as a quote does.
    pages = {page.name for page, _ in QUOTED} | {page.name for page in PAGES if "<!-- cell:" in page.read_text()}
    assert len(QUOTED) > 30, len(QUOTED)
    assert {"README.md", "tune.md", "caveats.md", "presets.md", "troubleshooting.md"} <= pages, pages


@pytest.mark.parametrize("number, value, holds", [
    ("0.0094", 0.009435245581946134, True), ("0.0095", 0.009435245581946134, False),
    ("1818", 1818, True), ("1820", 1818, False), ("60", 60, True), ("4.93e7", 49318020.775, True),
    ("4.4", 4.4034743, True), ("4", 4.4034743, True), ("4.5", 4.4034743, False),
    ("1.469653942039896", 1.469653942039896, True),
])
def test_a_number_holds_to_the_digits_it_is_written_with(number, value, holds):
    assert hooks.quote_matches(number, value) is holds


def test_editing_a_committed_result_fails_the_page(tmp_path):
    """A copy of a committed result folder and a page quoting it: the quote holds, then the file is edited (as a
    rerun that moved the figure would) and the same page no longer does."""
    shutil.copytree(ROOT / "docs" / "results" / "generic" / "panda", tmp_path / "generic" / "panda")
    shutil.copy(ROOT / "docs" / "results" / "tune" / "panda" / "trials.csv", tmp_path / "trials.csv")
    metrics = tmp_path / "generic" / "panda" / "metrics.json"
    data = json.loads(metrics.read_text())
    written = f"{max(data['steady_rms_error']):.2g}"  # the committed figure, as a page would quote it
    infeasible = sum(",infeasible," in line for line in (tmp_path / "trials.csv").read_text().splitlines())
    page = (f"The Panda tracks within {written} rad<!-- quote: generic/panda/metrics.json steady_rms_error max -->, "
            f"its tune had {infeasible}<!-- quote: trials.csv status=infeasible count --> infeasible trials.")
    assert hooks.check_quotes(page, tmp_path) == []
    data["steady_rms_error"][0] = 0.0101  # above every joint, as a rerun might move it
    metrics.write_text(json.dumps(data))
    trials = tmp_path / "trials.csv"
    trials.write_text(trials.read_text().replace(",infeasible,", ",ok,", 1))
    problems = hooks.check_quotes(page, tmp_path)
    assert len(problems) == 2 and problems[0].startswith(f"{written} written, its file gives 0.01"), problems
    assert problems[1].startswith(f"{infeasible} written, its file gives {infeasible - 1}"), problems


def test_a_quote_that_names_nothing_fails(tmp_path):
    assert hooks.check_quotes("1.0<!-- quote: nowhere.json x -->", tmp_path)  # no file
    (tmp_path / "m.json").write_text(json.dumps({"a": [1.0, 2.0]}))
    assert hooks.check_quotes("2<!-- quote: m.json a max -->", tmp_path) == []
    assert hooks.check_quotes("2<!-- quote: m.json b max -->", tmp_path)  # no key
    assert hooks.check_quotes("2<!-- quote: m.json a -->", tmp_path)  # two values, none chosen
    assert hooks.check_quotes("a figure <!-- quote: m.json a max -->", tmp_path)  # no number before it
    # A list of records inside a mapping: FILE#NAME, then picked as a CSV's rows are.
    (tmp_path / "r.json").write_text(json.dumps({"runs": [{"label": "x y", "e": 0.25}, {"label": "z", "e": 0.5}]}))
    assert hooks.check_quotes('0.25<!-- quote: r.json#runs "label=x y" e -->', tmp_path) == []
    assert hooks.check_quotes('0.5<!-- quote: r.json#runs "label=x y" e -->', tmp_path)  # another record's
    assert hooks.check_quotes('0.25<!-- quote: r.json#rows "label=x y" e -->', tmp_path)  # no such list
    assert hooks.check_quotes('0.25<!-- quote: r.json "label=x y" e -->', tmp_path)  # a mapping, not a list


def test_the_quotes_read_the_committed_files_they_name():
    for page, m in QUOTED:
        file = m.group("body").split()[0].partition("#")[0]
        assert (ROOT / "docs" / "results" / file).is_file(), f"{page.name}: {file}"
        assert re.fullmatch(r"[\w./-]+", file), file
