"""The pages in a real browser: headless Chromium (Debian's `chromium`) loads each page from a file,
with no JavaScript error; the Meshcat replay draws the arm; every image and link resolves."""

import html.parser
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from afofc_drake.pages import save_run_with_pages
from afofc_drake.pages.replay import empty_scene_html
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="headless Chromium is not installed (Debian package "
                                                           "`chromium`; .ci/run installs it)")
FLAGS = ["--headless", "--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader", "--hide-scrollbars",
         "--enable-logging=stderr", "--v=0", "--window-size=900,700"]


ATTEMPTS = 4  # starts of headless chromium before a page counts as never loading


def open_page(path: Path, screenshot: Path | None = None, budget_ms: int = 6000) -> list[str]:
    """Load ``path`` headless; returns the page's console lines (a screenshot is saved if asked)."""
    extra = [f"--screenshot={screenshot}"] if screenshot else ["--dump-dom"]
    command = [CHROMIUM, *FLAGS, f"--virtual-time-budget={budget_ms}", *extra, path.resolve().as_uri()]
    # Headless chromium now and then never exits (seen in CI, twice in a row, on a page that loads in seconds
    # otherwise): each start is a fresh browser with a short limit, and the page is judged all the same.
    for attempt in range(ATTEMPTS):
        try:
            out = subprocess.run(command, check=False, capture_output=True, text=True, timeout=60)
            break
        except subprocess.TimeoutExpired:
            if attempt == ATTEMPTS - 1:
                raise
    return [line for line in out.stderr.splitlines() if "CONSOLE" in line]


def js_errors(console: list[str]) -> list[str]:
    return [line for line in console if "Uncaught" in line or "ERROR:CONSOLE" in line]


class _Refs(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs = []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        for key in ("src", "href"):
            if tag in ("img", "a", "iframe") and attrs.get(key):
                self.refs.append(attrs[key])


def unresolved(page: Path) -> list[str]:
    parser = _Refs()
    parser.feed(page.read_text())
    assert parser.refs, f"{page} links to nothing"
    local = [r for r in parser.refs if "://" not in r and not r.startswith(("#", "mailto:"))]
    return [r for r in local if not (page.parent / r).is_file()]


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("pages") / "run"
    save_run_with_pages(simulate(load_scenario("paper-output-feedback", ["duration=3", "steady_start=1.5"])), folder)
    return folder


def test_a_page_with_a_script_error_is_caught(tmp_path):
    """The check itself can fail: a deliberate error is reported."""
    bad = tmp_path / "bad.html"
    bad.write_text("<html><body><script>undefined_function();</script></body></html>")
    assert js_errors(open_page(bad, budget_ms=500))


def test_run_report_loads_without_errors_and_every_reference_resolves(run_folder):
    report = run_folder / "report.html"
    assert unresolved(report) == []
    assert js_errors(open_page(report)) == []


def test_replay_draws_the_arm(run_folder, tmp_path):
    """The replay's screenshot differs from the same Meshcat page with an empty scene: the arm is drawn."""
    from PIL import Image

    empty = tmp_path / "empty.html"
    empty.write_text(empty_scene_html())
    shots = {}
    for name, page in (("replay", run_folder / "replay.html"), ("empty", empty)):
        console = open_page(page, screenshot=tmp_path / f"{name}.png")
        assert js_errors(console) == [], (name, js_errors(console))
        shots[name] = np.asarray(Image.open(tmp_path / f"{name}.png").convert("RGB"), dtype=int)
    assert len(np.unique(shots["replay"].reshape(-1, 3), axis=0)) > 50, "the replay page is blank"
    changed = np.max(np.abs(shots["replay"] - shots["empty"]), axis=2) > 40
    assert changed.mean() > 0.001, f"only {changed.mean():.2%} of the pixels show the arm"


@pytest.mark.slow
def test_reproduce_index_and_every_report_load_and_resolve(tmp_path):
    from afofc_drake.cli import main

    out = tmp_path / "reproduce"
    assert main(["reproduce", "--out", str(out), "--workers", "2"]) == 0
    pages = [out / "index.html", out / "recovery" / "report.html", *sorted(out.glob("runs/*/report.html"))]
    assert len(pages) == 6
    for page in pages:
        assert unresolved(page) == [], page
    assert js_errors(open_page(out / "index.html", budget_ms=2000)) == []
    text = (out / "index.html").read_text()
    assert "Fig. 1" in text and "Fig. 2" in text and "Why it tracks badly" in text and "Theorem 2" in text
