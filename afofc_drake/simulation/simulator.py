"""Drake's Simulator for a built loop: the scenario's integrator settings, the noise seed, the statistics."""

import copy

from pydrake.common import RandomGenerator
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig

from afofc_drake.loop import ClosedLoop
from afofc_drake.scenario import Scenario

SLIVER_STRETCH = 1e-9  # [-] relative: far below the 0.1 % Drake stretches by, far above the 4e-16 s slivers


def apply_simulator_config(config: SimulatorConfig, simulator: Simulator) -> None:
    """Drake's ApplySimulatorConfig, plus a maximum step larger by SLIVER_STRETCH under error control.

    Drake's error-controlled step stretches by up to 0.1 % to land on an event instead of leaving a
    sliver, then clamps the stretched step back to the maximum step (IntegratorBase::
    StepOnceErrorControlledAtMost). With a log period equal to the maximum step, one step in eight then
    ends 4e-16 s short of a publish and a full RK3 step is spent on the sliver (270 of a paper run's 2088
    steps). The larger maximum lets the stretch through; that run's q moves by 5e-14 rad at most.
    """
    ApplySimulatorConfig(config, simulator)
    if config.use_error_control:
        simulator.get_mutable_integrator().set_maximum_step_size(config.max_step_size * (1 + SLIVER_STRETCH))


def sample_grid_step(scenario: Scenario) -> float | None:
    """[s] The fixed step of a continuous loop that reads q through a sampled encoder (quantisation, noise or
    delay) on an error-controlled integrator whose maximum step is at least the encoder's period; None otherwise.

    The integrator stops at every encoder sample whatever it does. Error-controlled, it takes two steps a
    sample there: Drake keeps the ideal step of its last step that no event cut short, which its hysteresis
    holds just below the period, then spends a second step on the sliver to the sample (with a 1 ms delay:
    0.8998 ms then 0.1002 ms, every sample). One step from sample to sample takes about half the evaluations; against
    a run at accuracy 1e-7 it is as close as the error-controlled run under quantisation and delay, and a few times
    farther (micro-radians) under noise (docs/benchmarks.md, "Sampled sensing in a continuous loop"). A loop stiff
    enough to need steps below the period (a tiny observer eps) keeps its error control with a ``max_step_size``
    below the encoder's period.
    """
    config = scenario.simulator
    period = scenario.encoder.sample_period
    if (scenario.sampling.period > 0 or scenario.encoder.ideal or not config.use_error_control
            or config.max_step_size < period):
        return None
    return period


def make_simulator(loop: ClosedLoop, scenario: Scenario) -> Simulator:
    """A Simulator with the scenario's integrator settings (on the encoder's sample grid where
    ``sample_grid_step`` says so), the encoder noise seed and the holds' initial values applied."""
    simulator = Simulator(loop.diagram)
    config, step = scenario.simulator, sample_grid_step(scenario)
    if step is not None:
        config = copy.copy(config)
        config.use_error_control, config.max_step_size = False, step
    apply_simulator_config(config, simulator)
    if not scenario.encoder.ideal and scenario.encoder.noise_std > 0:
        # Only the noise source draws from the seed: its samples do not depend on which other blocks the
        # diagram holds (the whole diagram's SetRandomContext would hand the generator to every block in turn).
        noise = loop.subsystem("encoder_noise")
        noise.SetRandomContext(noise.GetMyMutableContextFromRoot(simulator.get_mutable_context()),
                               RandomGenerator(scenario.encoder.seed))
    loop.set_initial_values(simulator.get_mutable_context())
    return simulator


def integrator_statistics(simulator: Simulator) -> dict:
    integrator = simulator.get_integrator()
    return {
        "num_steps_taken": int(integrator.get_num_steps_taken()),
        "num_derivative_evaluations": int(integrator.get_num_derivative_evaluations()),
        "num_step_shrinkages_from_error_control": int(integrator.get_num_step_shrinkages_from_error_control()),
        "largest_step_size_taken": float(integrator.get_largest_step_size_taken()),
        "smallest_adapted_step_size_taken": float(integrator.get_smallest_adapted_step_size_taken()),
    }
