"""The arm and its controller in one process on one ``memq://`` bus, in lock-step: the test form of the two
processes (same classes, same messages, no sockets)."""

from __future__ import annotations

from pydrake.lcm import DrakeLcm

from afofc_drake.hardware.arm_process import ArmProcess
from afofc_drake.hardware.control_process import ControllerProcess
from afofc_drake.scenario import Scenario
from afofc_drake.simulation.outcome import Outcome
from afofc_drake.simulation.status import RunStatus


def run_lockstep_pair(scenario: Scenario, quiet: bool = True) -> tuple[Outcome, Outcome]:
    """(the arm's result, the controller's result) of ``scenario`` run to its end, tick by tick: the arm publishes
    its status, the controller answers, the arm applies the answer and steps."""
    lcm = DrakeLcm("memq://")
    log = (lambda line: None) if quiet else None
    arm = ArmProcess(scenario, lcm, log)
    control = ControllerProcess(scenario, lcm, log)

    def answered() -> None:
        for _ in range(4):  # memq delivers at the next handling: the status, then the command
            lcm.HandleSubscriptions(0)
            if arm.has_own_command():
                return

    arm.publish_status()
    while arm.step(answered):  # the arm's own tick loop (hardware.arm_process.ArmProcess.step)
        arm.publish_status()
    control.handle(0)
    return arm.result("lockstep"), control.result(RunStatus.OK, "", 0.0)
