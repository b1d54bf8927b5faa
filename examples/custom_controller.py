"""A controller of your own in the slot: PD made of two Drake primitives, plugged in through the contract.

    .venv/bin/python examples/custom_controller.py [--duration 4]

The occupant reads the slot's ports (``ControllerInputs``: q, x_desired, and v under state feedback) and
returns its torque port (``ControllerOutputs``). Registering it in ``CONTROLLERS`` is all it takes;
nothing in the fuzzy controller's builder changes.
"""

import argparse

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer

from afofc_drake.diagrams.controllers import CONTROLLERS, ControllerInputs, ControllerOutputs, Occupant
from afofc_drake.scenario import Scenario, load_scenario
from afofc_drake.simulation import simulate
from afofc_drake.validation import InputError


def add_my_pd(builder: DiagramBuilder, scenario: Scenario, inputs: ControllerInputs) -> ControllerOutputs:
    """tau = KP e1 + KD e2 with gains.KP, KD as torque gains [N m/rad, N m s/rad]; blocks my_pd_inputs, my_pd."""
    n = inputs.num_joints
    KP, KD = np.diag(scenario.gains.KP), np.diag(scenario.gains.KD)
    signals = builder.AddNamedSystem("my_pd_inputs", Multiplexer([2 * n, n, n]))
    builder.Connect(inputs.x_desired, signals.get_input_port(0))
    builder.Connect(inputs.q, signals.get_input_port(1))
    builder.Connect(inputs.v, signals.get_input_port(2))
    pd = builder.AddNamedSystem("my_pd", MatrixGain(np.hstack([KP, KD, -KP, -KD])))  # (q_d, q_d', q, q') -> tau
    builder.Connect(signals.get_output_port(), pd.get_input_port())
    return ControllerOutputs(pd.get_output_port(), np.full(n, np.inf))


def check_my_pd(scenario: Scenario) -> None:
    if scenario.feedback != "state":
        raise InputError("controller: my-pd reads the plant's velocity, so it needs feedback: state")


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=4.0)
    args = parser.parse_args(argv)
    CONTROLLERS["my-pd"] = Occupant(add_my_pd, check_my_pd, "PD from two Drake primitives (an example)")
    scenario = load_scenario("paper-state-feedback", ["controller=my-pd", f"duration={args.duration}",
                                                      f"steady_start={args.duration / 2}",
                                                      "gains.KP=[4000, 4000]", "gains.KD=[400, 400]"])
    result = simulate(scenario)
    print(f"my-pd: status {result.metrics['status']}, steady RMS error per joint "
          f"{', '.join(f'{v:.3g}' for v in result.metrics['steady_rms_error'])} rad")
    return result.metrics


if __name__ == "__main__":
    main()
