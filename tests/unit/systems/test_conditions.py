"""The comparison's plant conditions: joint friction, a late encoder, a payload added while the arm moves."""

import numpy as np
import pytest

from afofc_drake.laws.friction import friction_torque
from afofc_drake.loop import make_state_feedback_diagram
from afofc_drake.models import TwoLinkArm
from afofc_drake.models.robots import mass_matrix_at
from afofc_drake.scenario import FrictionConfig, PayloadConfig, load_scenario
from afofc_drake.simulation.run import add_payload
from afofc_drake.systems.encoder import Encoder
from afofc_drake.systems.joint_friction import JointFriction
from afofc_drake.validation import InputError


def test_friction_is_viscous_plus_smoothed_coulomb_against_the_motion():
    v = np.array([0.5, -2.0, 0.0])
    np.testing.assert_allclose(friction_torque(v, [1.0, 2.0, 3.0], [4.0, 5.0, 6.0], 0.1),
                               -(np.array([0.5, -4.0, 0.0]) + np.array([4.0, 5.0, 6.0]) * np.tanh(v / 0.1)))
    np.testing.assert_array_equal(friction_torque(v, [], [], 0.1), 0.0)


def test_the_friction_block_reads_the_velocity_half_of_the_state():
    block = JointFriction(FrictionConfig(viscous=[2.0, 0.0], coulomb=[0.0, 1.0], velocity_scale=0.5), 2)
    context = block.CreateDefaultContext()
    block.get_input_port().FixValue(context, [9.0, 9.0, 0.3, -0.4])
    np.testing.assert_allclose(block.get_output_port().Eval(context), [-0.6, -np.tanh(-0.8)])


def test_a_delayed_encoder_hands_each_reading_on_one_sample_late():
    encoder = Encoder(1, 0, 0.001, q0=[0.25], delay_samples=1)
    context = encoder.CreateDefaultContext()
    readings = []
    for q in (1.0, 2.0, 3.0):
        encoder.get_input_port().FixValue(context, [q])
        state = encoder.EvalUniquePeriodicDiscreteUpdate(context)
        context.SetDiscreteState(state)
        readings.append(encoder.get_output_port().Eval(context)[0])
    assert readings == [0.25, 1.0, 2.0]  # home first, then each sample one tick late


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


@pytest.mark.parametrize("override,field", [
    ("friction.viscous=[1, 2, 3]", "friction.viscous must have 2"), ("friction.coulomb=[-1]", "friction.coulomb"),
    ("payload.mass=-1", "payload.mass"), ("payload.at_time=20", "payload.at_time"),
    ("encoder.delay_samples=-1", "encoder.delay_samples"),
])
def test_bad_condition_values_are_named(override, field):
    with pytest.raises(InputError, match=field):
        load_scenario("paper-state-feedback", ["payload.mass=1.0", override] if "at_time" in override else [override])
