"""Drake's Simulator for a built loop: the scenario's integrator settings, the noise seed, the statistics."""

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


def make_simulator(loop: ClosedLoop, scenario: Scenario) -> Simulator:
    """A Simulator with the scenario's integrator settings, the encoder noise seed and the holds' initial values
    applied."""
    simulator = Simulator(loop.diagram)
    apply_simulator_config(scenario.simulator, simulator)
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
