"""The driver's chain in the in-process loop (issue 44): each behaviour acts in a run, as counted in its metrics, and
the same chain in the lock-step arm gives the same bits, a lost command included."""

import numpy as np
import pytest

from afofc_drake.laws.driver_kernel import command_loss_mask
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate
from afofc_drake.simulation.outcome import Metrics

SHORT = ["sampling.period=0.001", "sampling.plant=discrete", "duration=0.3", "steady_start=0.15"]
TICKS = 300


def _ages(mask: np.ndarray) -> np.ndarray:
    """[ticks] the command's age at each tick when the masked ticks' commands are lost."""
    ages, age = [], 0
    for lost in mask:
        age = age + 1 if lost else 0
        ages.append(age)
    return np.array(ages)


def _run(driver: str):
    outcome = simulate(load_scenario("paper-output-feedback", [*SHORT, f"driver={driver}"]))
    assert outcome.metrics.driver is not None and outcome.metrics.driver.ticks == TICKS
    return outcome


def test_a_lost_command_is_reused_and_counted():
    outcome = _run("!Iiwa {gravity_compensation: false, command_expiry: 0, watchdog_age: 1.0, "
                   "command_loss: {share: 0.1, seed: 1}}")
    counts = outcome.metrics.driver
    assert counts.reused_ticks == counts.dropped_ticks == int(command_loss_mask(0.1, 1, TICKS + 1)[:TICKS].sum()) > 0
    assert counts.expired_ticks == counts.braked_ticks == counts.rate_limited_ticks == 0
    assert outcome.ok


def test_an_old_command_expires_to_damping_as_its_age_says():
    outcome = _run("!Panda {gravity_compensation: false, lost_command_limit: 0, watchdog_age: 1.0, "
                   "command_expiry: 0.002, command_loss: {share: 0.5, seed: 2}}")
    ages = _ages(command_loss_mask(0.5, 2, TICKS + 1)[:TICKS])
    assert outcome.metrics.driver.expired_ticks == int((ages >= 3).sum()) > 0  # 3 ms old > 2 ms


def test_n_lost_in_a_row_stop_the_arm_and_the_brake_holds_to_the_end():
    outcome = _run("!Panda {gravity_compensation: false, lost_command_limit: 3, watchdog_age: 1.0, "
                   "command_loss: {share: 0.5, seed: 2}}")
    first = int(np.argmax(_ages(command_loss_mask(0.5, 2, TICKS + 1)[:TICKS]) >= 3))
    assert first > 0 and outcome.metrics.driver.braked_ticks == TICKS - first


def test_the_rate_limit_acts_and_holds_the_applied_torque_to_its_rate():
    outcome = _run("!Panda {gravity_compensation: false, low_pass_cutoff: 0, torque_rate_limit: 2.0}")
    counts = outcome.metrics.driver
    assert counts.rate_limited_ticks > 0
    tau = outcome.arrays["tau_applied"]  # logged every 10 ms: at most 10 ticks of 2 mN m each between samples
    assert np.abs(np.diff(tau, axis=0)).max() <= 2.0 * 0.01 * (1 + 1e-9)
    assert np.abs(outcome.arrays["tau"] - tau).max() > 0.1  # the command itself moved faster


def test_the_driver_counts_read_back_from_the_json():
    counts = _run("!Panda {}").metrics
    again = Metrics.from_dict(counts.to_dict())
    assert again.driver == counts.driver and "driver" in counts.to_dict()
    assert "driver_rate_limited_ticks" in counts.row(2)


def test_the_default_driver_changes_nothing():
    assert simulate(load_scenario("paper-output-feedback", SHORT)).metrics.driver is None


@pytest.mark.slow
def test_the_lockstep_arm_with_lost_commands_equals_the_in_process_run_to_the_last_bit():
    from afofc_drake.hardware.lcm_pair import run_lockstep_pair

    driver = ("driver=!Panda {lost_command_limit: 0, watchdog_age: 1.0, command_expiry: 0.002, "
              "command_loss: {share: 0.3, seed: 5}}")
    scenario = load_scenario("paper-output-feedback", [*SHORT, driver])
    in_process = simulate(scenario)
    arm, controller = run_lockstep_pair(scenario)
    assert arm.ok and controller.ok, arm.message
    for name in ("q", "v", "tau_applied"):
        assert np.array_equal(in_process.arrays[name], arm.arrays[name]), name
    assert arm.metrics.driver == in_process.metrics.driver and in_process.metrics.driver.expired_ticks > 0


@pytest.mark.slow
def test_the_arm_stopped_by_lost_commands_faults_as_libfranka_at_the_tick_the_in_process_run_brakes():
    from afofc_drake.hardware.arm_process import FAULT_EXIT_CODES
    from afofc_drake.hardware.lcm_pair import run_lockstep_pair

    driver = "driver=!Panda {lost_command_limit: 3, watchdog_age: 1.0, command_loss: {share: 0.5, seed: 2}}"
    scenario = load_scenario("paper-output-feedback", [*SHORT, driver])
    in_process = simulate(scenario)
    arm, _ = run_lockstep_pair(scenario)
    first = int(np.argmax(_ages(command_loss_mask(0.5, 2, TICKS + 1)[:TICKS]) >= 3))
    assert arm.metrics.arm.fault == "lost_commands" in FAULT_EXIT_CODES
    assert arm.metrics.arm.fault_tick == first  # the pair stops there (it does not run the brake)
    assert in_process.metrics.driver.braked_ticks == TICKS - first
