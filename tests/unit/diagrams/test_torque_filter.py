"""The optional torque filter: its step responses in closed form, and off means no block."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from afofc_drake.diagrams.torque_filter import TorqueFilterConfig, add_torque_filter
from afofc_drake.scenario import load_scenario
from afofc_drake.validation import InputError


def _filtered_step(time_constant: float, sample_period: float, t: float) -> np.ndarray:
    builder = DiagramBuilder()
    step = builder.AddSystem(ConstantVectorSource([2.0, -1.0]))
    out = add_torque_filter(config=TorqueFilterConfig(time_constant), builder=builder, tau=step.get_output_port(),
                            sample_period=sample_period)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)
    simulator.AdvanceTo(t)
    return out.Eval(diagram.GetSubsystemContext(out.get_system(), simulator.get_context()))


def test_the_sampled_filter_is_the_exact_step_with_the_ticks_own_torque_passed_through():
    h, T = 0.001, 0.005
    k = 7  # after the updates at ticks 0..6, the output at tick 7: 1 - a^(k+1) of the step
    y = _filtered_step(T, h, k * h)
    a = math.exp(-h / T)
    np.testing.assert_allclose(y, np.array([2.0, -1.0]) * (1 - a ** (k + 1)), rtol=1e-12)


def test_the_continuous_filter_is_a_first_order_lag():
    T, t = 0.02, 0.03
    np.testing.assert_allclose(_filtered_step(T, 0.0, t), np.array([2.0, -1.0]) * (1 - math.exp(-t / T)),
                               rtol=1e-6)


def test_off_adds_no_block_and_returns_the_same_port():
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource([1.0]))
    assert add_torque_filter(config=TorqueFilterConfig(), builder=builder, tau=source.get_output_port(),
                             sample_period=0.001) is source.get_output_port()
    assert builder.GetSystems() == [source]


def test_a_negative_time_constant_is_one_line_naming_the_field():
    with pytest.raises(InputError, match="torque_filter.time_constant"):
        load_scenario("paper-output-feedback", ["torque_filter.time_constant=-0.01"])
