"""Every benchmark script imports: the names it takes from the package and from its neighbours exist (a benchmark is
run by hand, so a renamed function would otherwise be found only then). Their figures are not checked here."""

import importlib
import sys
from pathlib import Path

import pytest

BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"


@pytest.mark.parametrize("name", sorted(path.stem for path in BENCHMARKS.glob("*.py")))
def test_the_benchmark_imports(name, monkeypatch):
    monkeypatch.syspath_prepend(str(BENCHMARKS))  # as `cd benchmarks && python NAME.py` puts it on the path
    monkeypatch.setattr(sys, "argv", [name])
    module = importlib.import_module(name)
    assert module.__doc__, f"benchmarks/{name}.py has no docstring saying how to run it"
