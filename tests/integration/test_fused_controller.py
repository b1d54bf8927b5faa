"""The fused fuzzy controller (one Python block, ``controller_law``) against the same controller as blocks of their
own (``controller.fused=false``: ``AdaptiveFuzzyController``, ``RobustAdaptiveTerm``, ``torque_sum``,
``fuzzy_budget``, ``saturation``, ``joint_scale``): every logged array equal to the last bit, continuous and at 1 kHz,
on the paper's arm, the UR5 (a per-joint scale) and the Panda (the mass-matrix scale K and per-joint budgets b)."""

import numpy as np
import pytest

from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

PANDA = "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}"
DISCRETE = ["sampling.period=0.001", "sampling.plant=discrete"]
CASES = {
    "paper-output-feedback": ("paper-output-feedback", ["duration=3", "steady_start=1"]),
    "paper-state-feedback": ("paper-state-feedback", ["duration=3", "steady_start=1"]),
    "ur5": ("ur5-output-feedback", ["duration=2", "steady_start=1"]),
    "ur5-1kHz": ("ur5-output-feedback", ["duration=1", "steady_start=0.5", *DISCRETE]),
    # the fused form folds the observer's step (Tustin here: C != A) into its call, the unfused one has its block
    "ur5-1kHz-tustin": ("ur5-output-feedback", ["duration=1", "steady_start=0.5", "observer.discretisation=tustin",
                                                *DISCRETE]),
    "paper-1kHz-encoder": ("paper-output-feedback", ["duration=1", "steady_start=0.5", "encoder.counts_per_rev=4096",
                                                     *DISCRETE]),
    "panda": ("arm-output-feedback", [PANDA, "duration=1", "steady_start=0.5", "sampling.period=0",
                                      "sampling.plant=continuous"]),
    # K read once at the centre: the dense K inside the law's assembly (the preset reads it at q_d, after the law)
    "panda-centre": ("arm-output-feedback", [PANDA, "duration=1", "steady_start=0.5", "sampling.period=0",
                                             "sampling.plant=continuous", "controller.joint_scale.posture=centre"]),
    "panda-1kHz": ("arm-output-feedback", [PANDA, "duration=1", "steady_start=0.5"]),
}


@pytest.mark.parametrize("case", CASES)
def test_the_fused_controller_runs_the_blocks_run_to_the_last_bit(case):
    preset, sets = CASES[case]
    blocks, fused = (simulate(load_scenario(preset, [*sets, f"controller.fused={f}"])) for f in ("false", "true"))
    assert blocks.status == fused.status == "ok"
    assert set(blocks.arrays) == set(fused.arrays)
    for name, array in blocks.arrays.items():
        np.testing.assert_array_equal(fused.arrays[name], array, err_msg=name)



@pytest.mark.parametrize("case,dense", [("ur5", False), ("panda-centre", True)])
def test_the_cases_cover_a_budget_and_a_dense_scale(case, dense):
    """What the cases above exercise: budgets b_j > 1 and K off the identity (diagonal on the UR5, dense on the
    Panda), so that the fused assembly is held to ``fuzzy_budget`` and ``joint_scale`` where they act."""
    preset, sets = CASES[case]
    law = make_closed_loop_diagram(load_scenario(preset, sets)).subsystem("controller_law")
    assert law.budget.max() > 1.1
    off_diagonal = law.scale - np.diag(np.diag(law.scale))
    assert not np.allclose(np.diag(law.scale), 1.0) and (np.abs(off_diagonal).max() > 0.1) == dense
