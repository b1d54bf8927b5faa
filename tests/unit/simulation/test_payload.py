"""``simulation.run.add_payload``: the payload the comparison adds to the last link while the arm moves."""

import numpy as np

from afofc_drake.loop import make_state_feedback_diagram
from afofc_drake.models import TwoLinkArm
from afofc_drake.models.robots import mass_matrix_at
from afofc_drake.scenario import PayloadConfig, load_scenario
from afofc_drake.simulation.run import add_payload


def test_the_payload_makes_the_plant_the_heavier_arm_exactly():
    """A point mass of 1 kg at the tip of link 2 (x = l2 in its frame) is the TwoLinkArm with m2 + 1."""
    scenario = load_scenario("paper-state-feedback")
    loop = make_state_feedback_diagram(scenario)
    context = loop.diagram.CreateDefaultContext()
    add_payload(loop, context, PayloadConfig(mass=1.0, offset=[scenario.plant.l2, 0.0, 0.0]))
    plant = loop.subsystem("plant")
    plant_context = plant.GetMyContextFromRoot(context)
    heavier = TwoLinkArm(m2=scenario.plant.m2 + 1.0)
    for q in ([0.3, -0.7], [1.2, 2.0]):
        plant.SetPositions(plant.GetMyMutableContextFromRoot(context), q)
        np.testing.assert_allclose(plant.CalcMassMatrix(plant_context), heavier.mass_matrix(np.array(q)), rtol=1e-12)
    assert not np.allclose(mass_matrix_at(plant, [0.3, -0.7]), heavier.mass_matrix(np.array([0.3, -0.7])))
