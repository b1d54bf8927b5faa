"""The driver's block in a Drake diagram, as ``diagrams.drivers.add_driver_chain`` wires it (its memory a ZeroOrderHold
of its output): stepped by the Simulator tick by tick, it reuses a lost command, stops the arm and counts; the chain's
counts and stop read back from the context; ``!Direct`` builds nothing in process."""

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, PassThrough

from afofc_drake.diagrams.drivers import Direct, Panda, add_driver_chain

H = 0.001


def _arm_chain(config, n: int):
    builder = DiagramBuilder()
    command = builder.AddSystem(PassThrough(n))
    state = builder.AddSystem(PassThrough(2 * n))
    chain = add_driver_chain(config=config, builder=builder, tau=command.get_output_port(),
                             state=state.get_output_port(), period=H, duration=1.0, gravity_model=None, in_arm=True)
    builder.ExportInput(command.get_input_port(), "command")
    builder.ExportInput(state.get_input_port(), "state")
    builder.ExportInput(chain.fault, "fault")
    if chain.arrived is not None:
        builder.ExportInput(chain.arrived, "arrived")
    builder.ExportOutput(chain.torque, "torque")
    return builder.Build(), chain


def test_the_chain_in_the_arm_reuses_lost_commands_stops_the_arm_and_counts():
    config = Panda(gravity_compensation=False, low_pass_cutoff=0.0, torque_rate_limit=float("inf"),
                   lost_command_limit=3, command_expiry=0.0, watchdog_age=1.0, brake_damping=10.0)
    diagram, chain = _arm_chain(config, 1)
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    diagram.GetInputPort("state").FixValue(context, [0.0, 0.5])
    diagram.GetInputPort("fault").FixValue(context, [0.0])
    fresh = [1, 0, 1, 0, 0, 0, 1, 1]
    torques, stops = [], []
    for k, arrived in enumerate(fresh):
        diagram.GetInputPort("command").FixValue(context, [k + 1.0])
        diagram.GetInputPort("arrived").FixValue(context, [float(arrived)])
        if k == 0:
            simulator.Initialize()
        torques.append(diagram.GetOutputPort("torque").Eval(context)[0])
        stops.append(chain.stopped(context))
        simulator.AdvanceTo((k + 1) * H)
    np.testing.assert_array_equal(torques, [1, 1, 3, 3, 3, -5, -5, -5])  # the 3rd lost in a row: -D q' (latched)
    assert stops == [False] * 5 + [True] * 3
    counts = chain.counts(context)
    assert (counts.reused_ticks, counts.braked_ticks, counts.ticks) == (4, 3, 8)


def test_direct_in_the_arm_is_the_guard_alone_and_brakes_on_the_fault():
    diagram, chain = _arm_chain(Direct(gravity_compensation=False, brake_damping=10.0), 2)
    assert chain.arrived is None
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("command").FixValue(context, [5.0, 6.0])
    diagram.GetInputPort("state").FixValue(context, [0.0, 0.0, 1.0, -2.0])
    diagram.GetInputPort("fault").FixValue(context, [0.0])
    np.testing.assert_array_equal(diagram.GetOutputPort("torque").Eval(context), [5.0, 6.0])
    diagram.GetInputPort("fault").FixValue(context, [1.0])
    np.testing.assert_array_equal(diagram.GetOutputPort("torque").Eval(context), [-10.0, 20.0])


def test_the_chain_builds_nothing_for_direct_in_process():
    builder = DiagramBuilder()
    tau = builder.AddSystem(ConstantVectorSource([1.0, 2.0])).get_output_port()
    state = builder.AddSystem(ConstantVectorSource([0.0] * 4)).get_output_port()
    assert add_driver_chain(config=Direct(), builder=builder, tau=tau, state=state, period=H, duration=1.0,
                            gravity_model=None, in_arm=False) is None
