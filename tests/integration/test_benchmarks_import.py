"""Every benchmark and research script imports: the names it takes from the package and from its neighbours exist (a
benchmark or a study is run by hand, so a renamed function would otherwise be found only then). Their figures are not
checked here."""

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = sorted([*(ROOT / "benchmarks").glob("*.py"), *(ROOT / "research").rglob("*.py")])


@pytest.mark.parametrize("path", SCRIPTS, ids=lambda path: str(path.relative_to(ROOT)))
def test_the_script_imports(path, monkeypatch):
    monkeypatch.syspath_prepend(str(path.parent))  # as `python FOLDER/NAME.py` puts its folder on the path
    monkeypatch.setattr(sys, "argv", [path.name])
    # Under a name of its own: research/cure/table.py and a benchmark may share a stem with another module.
    spec = importlib.util.spec_from_file_location(f"_script_{path.parent.name}_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.__doc__, f"{path.relative_to(ROOT)} has no docstring saying how to run it"


def test_the_scripts_are_found():
    names = {str(path.relative_to(ROOT)) for path in SCRIPTS}
    assert {"benchmarks/run.py", "benchmarks/bench_peers.py", "research/chatter_study.py",
            "research/cure/measure.py"} <= names, names
