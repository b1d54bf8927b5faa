"""A continuous loop that reads q through a sampled encoder steps from sample to sample
(``simulation.simulator.sample_grid_step``): one step a sample, as close to a tight-accuracy run as the
error-controlled run it replaces, and nothing else changes."""

import copy

import numpy as np
import pytest

from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import collect_arrays
from afofc_drake.simulation.simulator import apply_simulator_config, make_simulator, sample_grid_step

pytestmark = pytest.mark.slow

ENCODER = ["encoder.counts_per_rev=4096", "duration=0.5", "steady_start=0.25"]


def _run(scenario, accuracy=None, max_step=None, off_the_grid=False):
    """(q, steps) of the run as make_simulator sets it up, or ``off_the_grid`` on the scenario's own
    error-controlled settings (or tighter ones)."""
    loop = make_closed_loop_diagram(scenario)
    simulator = make_simulator(loop, scenario)
    if off_the_grid:
        config = copy.copy(scenario.simulator)
        config.accuracy = accuracy or config.accuracy
        config.max_step_size = max_step or config.max_step_size
        apply_simulator_config(config, simulator)
    simulator.Initialize()
    simulator.AdvanceTo(scenario.duration)
    return collect_arrays(loop, simulator.get_context())["q"], simulator.get_integrator().get_num_steps_taken()


def test_which_loops_step_on_the_sample_grid():
    assert sample_grid_step(load_scenario("paper-output-feedback")) is None  # ideal encoder
    assert sample_grid_step(load_scenario("paper-output-feedback", ENCODER)) == 0.001
    assert sample_grid_step(load_scenario("paper-output-feedback", ["encoder.noise_std=0.001"])) == 0.001
    # a fixed-step integrator already steps at most to each sample; a sampled controller is discrete
    assert sample_grid_step(load_scenario("ur5-output-feedback", ENCODER)) is None
    assert sample_grid_step(load_scenario("tuned-output-feedback", ENCODER)) is None
    # a maximum step below the period: the error control stays
    assert sample_grid_step(load_scenario("paper-output-feedback", [*ENCODER, "simulator.max_step_size=0.0005"])) is None


def test_the_encoder_run_takes_one_step_a_sample_and_is_as_accurate_as_the_error_controlled_one():
    scenario = load_scenario("paper-output-feedback", ENCODER)
    q_grid, grid_steps = _run(scenario)
    assert grid_steps == 500  # 0.5 s of 1 ms samples
    q_reference, _ = _run(scenario, accuracy=1e-7, max_step=0.0009, off_the_grid=True)
    q_controlled, steps = _run(scenario, off_the_grid=True)
    assert steps > 500  # more than one step a sample: the run it replaces
    grid_error = np.max(np.abs(q_grid - q_reference))
    controlled_error = np.max(np.abs(q_controlled - q_reference))
    print(f"max |q - q(accuracy 1e-7)|: grid {grid_error:.2e}, error-controlled {controlled_error:.2e} rad")
    assert grid_error <= 2 * controlled_error + 1e-9, (grid_error, controlled_error)
