"""Shared fixtures."""

import pytest

from afofc_drake.loop import closed_loop


@pytest.fixture
def no_diagram_build(monkeypatch):
    """Makes adding a loop's first block fail the test: bad input must be rejected before that."""

    def no_build(*_a, **_k):
        raise AssertionError("a diagram was built for an invalid scenario")

    monkeypatch.setattr(closed_loop, "DiagramBuilder", no_build)
