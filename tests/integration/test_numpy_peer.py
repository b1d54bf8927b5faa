"""The hand-written peer that bench_peers.py times the UR5 loop against (benchmarks/numpy_peer.py: numpy and
Pinocchio's ABA, the same law and RK3 steps) integrates the same loop: a peer that had drifted from the law would
time another controller. Its fuzzy box is narrowed here so that the projection acts within the run, on the joints
whose box the budget widens (b_j > 1) too."""

import dataclasses
import sys
from pathlib import Path

import numpy as np

from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from numpy_peer import peer_loop


def test_the_peer_integrates_the_ur5_loop_to_round_off():
    scenario = load_scenario("ur5-output-feedback", ["controller.fuzzy.lo=-8.0", "controller.fuzzy.hi=8.0"])
    scenario = dataclasses.replace(scenario, duration=2.0, steady_start=1.0)
    run_peer, _ = peer_loop(scenario)
    q_peer = run_peer()
    run = simulate(scenario)
    theta = run.arrays["theta_max"].reshape(-1)
    assert theta.max() > 8.0  # the projection acted: the box's edge was passed
    index = np.rint(run.arrays["t"] / scenario.simulator.max_step_size).astype(int)
    np.testing.assert_allclose(q_peer[index], run.arrays["q"], rtol=0, atol=1e-11)
