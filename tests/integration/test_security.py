"""No server of a run or a study listens beyond the loopback interface."""

import os

import psutil
import pytest

from afofc_drake.pages import save_run_with_pages
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate
from afofc_drake.studies.engine import engine
from afofc_drake.studies.sweep import run_sweep, sweep_spec_from_text

LOOPBACK = ("127.", "::1")


def _listening(pids: set[int]) -> list[tuple[int, str, int]]:
    return [(c.pid, c.laddr.ip, c.laddr.port) for c in psutil.net_connections(kind="inet")
            if c.status == psutil.CONN_LISTEN and c.pid in pids]


def _tree() -> set[int]:
    me = psutil.Process(os.getpid())
    return {me.pid, *(p.pid for p in me.children(recursive=True))}


def test_the_replay_and_a_sweep_listen_on_loopback_only(tmp_path):
    if not _listening({os.getpid()}) and not psutil.net_connections(kind="inet"):
        pytest.skip("this machine lists no sockets")
    result = simulate(load_scenario("paper-output-feedback", ["duration=0.2", "steady_start=0.1"]))
    save_run_with_pages(result, tmp_path / "run")  # the replay starts this process's Meshcat server
    spec = sweep_spec_from_text("base: paper-state-feedback\nset: [duration=0.2, steady_start=0.1]\n"
                                "grid: {observer.eps: [0.01, 0.02]}\n")
    with engine(workers=2) as client:
        run_sweep(spec, tmp_path / "sweep", client=client, progress=False)
        found = _listening(_tree())  # the scheduler, the workers, their nannies and the Meshcat server
    assert found, "expected the Meshcat server and the cluster to be listening"
    assert any(port >= 7000 and pid == os.getpid() for pid, _, port in found), found  # Meshcat is among them
    beyond = [f for f in found if not f[1].startswith(LOOPBACK)]
    assert not beyond, f"listening beyond loopback: {beyond}"
