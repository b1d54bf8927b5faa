"""The Theorem 1 and Theorem 2 diagrams: wiring, no velocity under output feedback, options."""

import dataclasses

import numpy as np
import pytest
from pydrake.systems.primitives import Integrator, MatrixGain, Saturation

from afofc_drake.loop import make_closed_loop_diagram, make_output_feedback_diagram, make_state_feedback_diagram
from afofc_drake.scenario import DisturbanceConfig, EncoderConfig, apply_overrides, load_scenario
from afofc_drake.simulation import simulate
from afofc_drake.systems.controller_law import ControllerLaw


@pytest.fixture(scope="module")
def paper():
    return load_scenario("paper-output-feedback")


def names(loop):
    return {s.get_name() for s in loop.diagram.GetSystems()}


@pytest.mark.parametrize("fused", [True, False])
def test_blocks_are_named_and_loops_differ_only_in_the_error_source(paper, fused):
    paper = apply_overrides(paper, [f"controller.fused={str(fused).lower()}"])
    sf, of = make_state_feedback_diagram(paper), make_output_feedback_diagram(paper)
    common = {"plant", "reference", "fuzzy_controller", "robust_term", "position_error"}
    common |= {"controller_law", "controller_split"} if fused else {"sliding_gain", "fuzzy_input", "saturation",
                                                                    "torque_sum"}
    assert common <= names(sf) and common <= names(of)
    assert "observer" in names(of) and "observer" not in names(sf)
    assert {"velocity_sensor", "velocity_error"} <= names(sf) and "velocity_sensor" not in names(of)
    if fused:  # Theta and theta_s are C++ Integrators' states, the arithmetic (s, x, laws, torque) one Python block
        assert isinstance(of.subsystem("fuzzy_controller"), Integrator)
        assert isinstance(of.subsystem("controller_law"), ControllerLaw)
        assert not {"sliding_gain", "fuzzy_input", "saturation", "torque_sum"} & names(of)
    else:
        assert isinstance(of.subsystem("sliding_gain"), MatrixGain)
        assert isinstance(of.subsystem("saturation"), Saturation)
    assert sf.feedback == "state" and of.feedback == "output"


def _random_context(loop, seed=0):
    rng = np.random.default_rng(seed)
    context = loop.diagram.CreateDefaultContext()
    x = context.get_continuous_state_vector().CopyToVector()
    context.SetContinuousState(x + rng.uniform(-0.5, 0.5, x.size))
    return context


def _torque(loop, context):
    plant = loop.subsystem("plant")
    return plant.get_actuation_input_port().Eval(plant.GetMyContextFromRoot(context)).copy()


@pytest.mark.parametrize("feedback,reads_velocity", [("output", False), ("state", True)])
def test_only_state_feedback_reads_the_plant_velocity(paper, feedback, reads_velocity):
    loop = make_closed_loop_diagram(paper, feedback)
    context = _random_context(loop)
    before = _torque(loop, context)
    plant = loop.subsystem("plant")
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetVelocities(plant_context, plant.GetVelocities(plant_context) + np.array([0.7, -1.3]))
    after = _torque(loop, context)
    if reads_velocity:
        assert np.max(np.abs(after - before)) > 1e-6
    else:
        np.testing.assert_array_equal(after, before)


def test_saturation_bound_is_S1_plus_S2_and_clips(paper):
    loop = make_output_feedback_diagram(paper)
    assert loop.torque_bound == pytest.approx((10 + 0.1) + (10 + 0.1))
    context = loop.diagram.CreateDefaultContext()
    controller = loop.subsystem("fuzzy_controller")
    # Theta far outside its box (a state the projection never reaches) must still be clipped.
    controller.GetMyMutableContextFromRoot(context).SetContinuousState(np.full(1250, 50.0))
    np.testing.assert_allclose(_torque(loop, context), [20.2, 20.2])


def test_constant_disturbance_enters_the_plant(paper):
    scenario = dataclasses.replace(paper, disturbance=DisturbanceConfig(kind="constant", amplitude=[3.0, -2.0]))
    loop = make_output_feedback_diagram(scenario)
    context = _random_context(loop, seed=3)
    split = loop.subsystem("controller_split")  # its first output: the controller's tau
    tau = split.get_output_port(0).Eval(split.GetMyContextFromRoot(context))
    np.testing.assert_allclose(_torque(loop, context), tau + np.array([3.0, -2.0]), atol=1e-12)
    assert "disturbance" in names(loop)


def test_sinusoidal_disturbance_slows_nothing_down_and_changes_the_run(paper):
    short = dataclasses.replace(paper, duration=2.0, steady_start=1.0)
    base = simulate(short)
    disturbed = simulate(dataclasses.replace(short, disturbance=DisturbanceConfig(
        kind="sinusoid", amplitude=[5.0, 5.0], frequency=3.0)))
    assert np.max(np.abs(base.arrays["q"] - disturbed.arrays["q"])) > 1e-3


def test_encoder_quantises_and_seeded_noise_is_reproducible(paper):
    cpr = 1024
    short = dataclasses.replace(paper, duration=1.0, steady_start=0.5,
                                encoder=EncoderConfig(counts_per_rev=cpr, sample_period=0.001))
    run = simulate(short)
    counts = run.arrays["q_measured"] / (2 * np.pi / cpr)
    np.testing.assert_allclose(counts, np.round(counts), atol=1e-9)
    # a reading is at most half a count plus one sample's motion away from the true q
    max_motion = np.max(np.abs(run.arrays["v"])) * 0.001
    assert np.max(np.abs(run.arrays["q_measured"] - run.arrays["q"])) <= np.pi / cpr + max_motion + 1e-12
    noisy = lambda seed: simulate(dataclasses.replace(short, encoder=EncoderConfig(noise_std=1e-3, seed=seed)))
    a, b, c = noisy(1), noisy(1), noisy(2)
    np.testing.assert_array_equal(a.arrays["q_measured"], b.arrays["q_measured"])
    assert np.max(np.abs(a.arrays["q_measured"] - c.arrays["q_measured"])) > 1e-4
    noise = a.arrays["q_measured"] - a.arrays["q"]
    assert 0.5e-3 < np.std(noise) < 2e-3
