"""``simulation.run.add_payload``: the payload the comparison adds to the last link while the arm moves."""

import numpy as np
import pytest

from afofc_drake.loop import make_state_feedback_diagram
from afofc_drake.models import TwoLinkArm
from afofc_drake.models.robots import mass_matrix_at
from afofc_drake.scenario import PayloadConfig, load_scenario
from afofc_drake.simulation.run import add_payload
from afofc_drake.validation import InputError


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


def test_a_payload_on_a_named_link_is_that_link_heavier():
    """``payload.body`` names the link that holds it: 1 kg at the tip of link 1 (x = l1, the elbow) is the TwoLinkArm
    with m1 + 1, and link 2 stays as it was."""
    scenario = load_scenario("paper-state-feedback")
    loop = make_state_feedback_diagram(scenario)
    context = loop.diagram.CreateDefaultContext()
    add_payload(loop, context, PayloadConfig(mass=1.0, offset=[scenario.plant.l1, 0.0, 0.0], body="link1"))
    plant = loop.subsystem("plant")
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), [0.3, -0.7])
    np.testing.assert_allclose(plant.CalcMassMatrix(plant.GetMyContextFromRoot(context)),
                               TwoLinkArm(m1=scenario.plant.m1 + 1.0).mass_matrix(np.array([0.3, -0.7])), rtol=1e-12)


def test_a_payload_on_a_link_the_arm_has_not_is_refused_before_the_run():
    with pytest.raises(InputError, match=r"^payload\.body: the arm has no link 'hand'; its links: link1, link2$"):
        load_scenario("paper-state-feedback", ["payload.mass=1.0", "payload.at_time=1.0", "payload.body=hand"])
