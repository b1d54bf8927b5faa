"""Shared fixtures."""

import pytest

from afofc_drake.simulation import run


@pytest.fixture
def no_diagram_build(monkeypatch):
    """Makes building a loop's diagram fail the test: bad input must be rejected before that."""

    def no_build(*_a, **_k):
        raise AssertionError("a diagram was built for an invalid scenario")

    monkeypatch.setattr(run, "make_closed_loop_diagram", no_build)
