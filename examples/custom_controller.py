"""A controller of your own in the slot: PD made of two Drake primitives, loaded by import as ``!Python``.

    .venv/bin/python examples/custom_controller.py [--duration 4]
    .venv/bin/afofc run paper-state-feedback --out F \\
        --set 'controller=!Python {factory: examples/custom_controller.py:my_pd, params: {kp: [4000], kd: [400]}}'

``error_pd`` is the same law on the slot's error port, which under ``feedback: output`` is the observer's e_hat
(with gains this high the observer must be faster than the paper's eps = 0.01, which peaks the loop to divergence):

    .venv/bin/afofc run paper-output-feedback --out F --set observer.eps=0.002 \\
        --set 'controller=!Python {factory: examples/custom_controller.py:error_pd, params: {kp: [4000], kd: [400]}}'

``my_pd(**params)`` is the factory: it checks its parameters and returns a builder ``add(*, builder, inputs)``
that reads the slot's ports (``ControllerInputs``: q, x_desired, and v under state feedback) and returns its
torque port (``ControllerOutputs``). The same scenario runs from ``afofc run``, ``sweep``, ``tune`` and
``compare``, on every worker of a local cluster or of a scheduler (the engine ships this file to them).
"""

import argparse

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer

from afofc_drake.diagrams.controllers import ControllerInputs, ControllerOutputs
from afofc_drake.validation import InputError


def my_pd(kp: list[float], kd: list[float]):
    """tau = kp e1 + kd e2, torque gains [N m/rad, N m s/rad] (one entry, or one per joint); state feedback."""
    if len(kp) != len(kd):
        raise InputError(f"kp and kd must have as many entries, got {len(kp)} and {len(kd)}")

    def add(*, builder: DiagramBuilder, inputs: ControllerInputs) -> ControllerOutputs:
        """Blocks my_pd_inputs, my_pd."""
        n = inputs.num_joints
        if inputs.v is None:
            raise InputError("controller: my_pd reads the plant's velocity, so it needs feedback: state")
        KP, KD = (np.diag(np.broadcast_to(np.asarray(g, dtype=float), (n,))) for g in (kp, kd))
        signals = builder.AddNamedSystem("my_pd_inputs", Multiplexer([2 * n, n, n]))
        builder.Connect(inputs.x_desired, signals.get_input_port(0))
        builder.Connect(inputs.q, signals.get_input_port(1))
        builder.Connect(inputs.v, signals.get_input_port(2))
        pd = builder.AddNamedSystem("my_pd", MatrixGain(np.hstack([KP, KD, -KP, -KD])))  # (q_d, q_d', q, q') -> tau
        builder.Connect(signals.get_output_port(), pd.get_input_port())
        return ControllerOutputs(pd.get_output_port(), np.full(n, np.inf))

    return add


def error_pd(kp: list[float], kd: list[float]):
    """tau = kp e1 + kd e2 on the slot's error e: the measured error under state feedback, the observer's e_hat
    under output feedback (the slot gives no v then), so the same factory runs under both."""
    if len(kp) != len(kd):
        raise InputError(f"kp and kd must have as many entries, got {len(kp)} and {len(kd)}")

    def add(*, builder: DiagramBuilder, inputs: ControllerInputs) -> ControllerOutputs:
        """Block error_pd."""
        n = inputs.num_joints
        KP, KD = (np.diag(np.broadcast_to(np.asarray(g, dtype=float), (n,))) for g in (kp, kd))
        pd = builder.AddNamedSystem("error_pd", MatrixGain(np.hstack([KP, KD])))  # (e1, e2) -> tau
        builder.Connect(inputs.e, pd.get_input_port())
        return ControllerOutputs(pd.get_output_port(), np.full(n, np.inf))

    return add


def main(argv=None) -> dict:
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation import simulate

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=4.0)
    args = parser.parse_args(argv)
    controller = f"controller=!Python {{factory: '{__file__}:my_pd', params: {{kp: [4000], kd: [400]}}}}"
    scenario = load_scenario("paper-state-feedback", [controller, f"duration={args.duration}",
                                                      f"steady_start={args.duration / 2}"])
    result = simulate(scenario)
    print(f"my_pd: status {result.status}, steady RMS error per joint "
          f"{', '.join(f'{v:.3g}' for v in result.metrics.steady_rms_error)} rad")
    return result.to_dict()


if __name__ == "__main__":
    main()
