"""The plant conditions' blocks: joint friction (``systems.joint_friction``) and a late encoder
(``systems.encoder``)."""

import numpy as np

from afofc_drake.laws.friction import friction_torque
from afofc_drake.scenario import FrictionConfig
from afofc_drake.systems.encoder import Encoder
from afofc_drake.systems.joint_friction import JointFriction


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


def test_an_encoder_on_a_held_input_reads_the_input_itself_or_one_reading_fewer_late():
    """``held_input`` (a discrete plant's q, which its step at the tick has already moved when the encoder would
    sample): no delay is the input rounded, through the input; a delay of d keeps d - 1 readings past the input."""
    step = 2 * np.pi / 4096
    direct = Encoder(1, 4096, 0.001, q0=[0.25], held_input=True)
    context = direct.CreateDefaultContext()
    assert context.num_discrete_state_groups() == 0
    direct.get_input_port().FixValue(context, [1.0001])
    assert direct.get_output_port().Eval(context)[0] == np.round(1.0001 / step) * step
    late = Encoder(1, 0, 0.001, q0=[0.25], delay_samples=2, held_input=True)
    context = late.CreateDefaultContext()
    readings = []
    for q in (1.0, 2.0, 3.0):  # the held q over each tick: the sample the step took
        late.get_input_port().FixValue(context, [q])
        context.SetDiscreteState(late.EvalUniquePeriodicDiscreteUpdate(context))
        readings.append(late.get_output_port().Eval(context)[0])
    assert readings == [0.25, 1.0, 2.0]  # after the tick of q = 3: the reading of two ticks before
