"""Each of the driver's blocks made to act, tick by tick, with its closed-form answer: the rate limiter (the
DriverGuard's former rate limit), libfranka's low-pass (a LinearSystem), the lost-command policy, the expiry, the
guard's brake and gravity compensation, the injected command loss."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LinearSystem

from afofc_drake.laws.driver import command_loss_mask, low_pass_gain, low_pass_matrices
from afofc_drake.systems.driver_command_loss import CommandLoss
from afofc_drake.systems.driver_expiry import CommandExpiry
from afofc_drake.systems.driver_guard import DriverGuard
from afofc_drake.systems.driver_lost_command import LostCommandPolicy
from afofc_drake.systems.driver_rate_limit import TorqueRateLimiter

H = 0.001


def _ticks(system, inputs_at, output: str, num_ticks: int):
    """The output ``output`` at each tick k of ``system`` alone, its inputs fixed by ``inputs_at(k)`` (a dict port
    name -> value) before the tick; the simulator then steps to the next tick (its updates at t_k)."""
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    outputs = []
    for k in range(num_ticks):
        for name, value in inputs_at(k).items():
            system.GetInputPort(name).FixValue(context, np.atleast_1d(np.asarray(value, dtype=float)))
        if k == 0:
            simulator.Initialize()
        outputs.append(np.array(system.GetOutputPort(output).Eval(context)))
        simulator.AdvanceTo((k + 1) * H)
    return np.array(outputs), context


def test_the_rate_limiter_ramps_a_step_at_its_limit_and_counts_the_ticks_it_acted():
    limiter = TorqueRateLimiter(2, H, 1000.0, count_after=0.005)
    out, context = _ticks(limiter, lambda k: {"command": [10.0, 0.5]}, "torque", 20)
    np.testing.assert_array_equal(out[:, 0], np.minimum(10.0, np.arange(1, 21, dtype=float)))  # 1 N m a tick
    np.testing.assert_array_equal(out[:, 1], 0.5)  # within the step at once
    assert limiter.counts(context) == (9, 4)  # ticks 0..8 limited; of them 5..8 at t >= 5 ms


def test_the_low_pass_is_libfrankas_first_order_filter_at_the_tick():
    g = low_pass_gain(100.0, H)
    block = LinearSystem(*low_pass_matrices(100.0, 1, H), H)
    out, _ = _ticks(block, lambda k: {"u0": [1.0]}, "y0", 10)
    np.testing.assert_allclose(out[:, 0], 1 - (1 - g) ** np.arange(1, 11), rtol=0, atol=1e-15)


def test_a_lost_command_reuses_the_last_and_n_lost_in_a_row_stop_the_arm():
    policy = LostCommandPolicy(1, H, lost_command_limit=3, watchdog_age=0.0)
    fresh = [1, 0, 1, 0, 0, 0, 1, 1]
    out, context = _ticks(policy, lambda k: {"command": [k + 1.0], "fresh": [fresh[k]]}, "command", len(fresh))
    np.testing.assert_array_equal(out[:, 0], [1, 1, 3, 3, 3, 3, 7, 8])
    ages, _ = _ticks(policy, lambda k: {"command": [k + 1.0], "fresh": [fresh[k]]}, "age", len(fresh))
    np.testing.assert_array_equal(ages[:, 0], [0, 1, 0, 1, 2, 3, 0, 0])
    stops, _ = _ticks(policy, lambda k: {"command": [k + 1.0], "fresh": [fresh[k]]}, "stop", len(fresh))
    np.testing.assert_array_equal(stops[:, 0], [0, 0, 0, 0, 0, 1, 1, 1])  # the 3rd lost in a row; latched
    assert policy.counts(context) == (4, 3)  # reused at ticks 1, 3, 4, 5; stopped at 5, 6, 7


def test_the_watchdog_stops_a_command_older_than_its_age():
    policy = LostCommandPolicy(1, H, lost_command_limit=0, watchdog_age=0.002)
    stops, _ = _ticks(policy, lambda k: {"command": [1.0], "fresh": [k == 0]}, "stop", 5)
    np.testing.assert_array_equal(stops[:, 0], [0, 0, 0, 1, 1])  # 3 ms old > 2 ms


def test_an_expired_command_gives_way_to_damping():
    expiry = CommandExpiry(2, H, command_expiry=0.1, damping=10.0)
    state = [0.0, 0.0, 1.0, -2.0]
    out, context = _ticks(expiry, lambda k: {"command": [5.0, 6.0], "age": [99 + k], "state": state}, "command", 4)
    np.testing.assert_array_equal(out, [[5.0, 6.0], [5.0, 6.0], [-10.0, 20.0], [-10.0, 20.0]])  # age 101 > 100
    assert expiry.expired_ticks(context) == 2


@pytest.mark.parametrize("port", ["fault", "stop"])
def test_the_guard_brakes_on_a_fault_or_a_stop_and_adds_gravity(port):
    guard = DriverGuard(2, H, gravity_compensation=True, brake_damping=10.0)
    other = "stop" if port == "fault" else "fault"

    def inputs(k):
        return {"command": [5.0, 6.0], "state": [0.0, 0.0, 1.0, -2.0], "gravity": [0.5, 0.25],
                port: [float(k >= 2)], other: [0.0]}

    out, context = _ticks(guard, inputs, "torque", 4)
    np.testing.assert_array_equal(out, [[5.5, 6.25], [5.5, 6.25], [-9.5, 20.25], [-9.5, 20.25]])
    assert guard.braked_ticks(context) == 2


def test_the_injected_loss_drops_the_masked_ticks():
    loss = CommandLoss(H, duration=0.05, share=0.3, seed=7)
    out, _ = _ticks(loss, lambda k: {"arrived": [1.0]}, "fresh", 50)
    mask = command_loss_mask(0.3, 7, 51)
    np.testing.assert_array_equal(out[:, 0], (~mask[:50]).astype(float))
    assert 0 < loss.dropped_ticks(0.05) == int(mask[:50].sum())


def test_the_chain_builds_nothing_for_direct_in_process():
    from afofc_drake.diagrams.drivers import Direct, add_driver_chain

    builder = DiagramBuilder()
    from pydrake.systems.primitives import ConstantVectorSource

    tau = builder.AddSystem(ConstantVectorSource([1.0, 2.0])).get_output_port()
    state = builder.AddSystem(ConstantVectorSource([0.0] * 4)).get_output_port()
    assert add_driver_chain(config=Direct(), builder=builder, tau=tau, state=state, period=H, duration=1.0,
                            gravity_model=None, in_arm=False) is None
