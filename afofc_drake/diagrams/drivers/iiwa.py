"""``driver: !Iiwa {...}``: the KUKA iiwa's LCM messages (lcmt_iiwa_status / lcmt_iiwa_command), torque mode.

As drake-iiwa-driver and Drake's ``SimIiwaDriver`` in torque mode: the arm publishes lcmt_iiwa_status every tick
(``IiwaStatusSender``) and applies lcmt_iiwa_command's ``joint_torque`` (``IiwaCommandReceiver``, kTorqueOnly), to
which it adds gravity compensation. The command's ``joint_position`` is read by the real driver (it must be the
measured q in torque mode); the simulated arm checks only its size.
"""


import dataclasses

import numpy as np
from drake import lcmt_iiwa_command, lcmt_iiwa_status
from pydrake.lcm import DrakeLcmInterface
from pydrake.manipulation import IiwaCommandReceiver, IiwaControlMode, IiwaStatusSender
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.drivers.common import DriverBehaviours, DriverPorts, DriverSettings, add_lcm_driver
from afofc_drake.validation import CheckContext


class IiwaMessages:
    """The iiwa's messages (any num_joints: the messages carry it), shared by ``Iiwa`` and ``Direct``."""

    STATUS_TYPE = lcmt_iiwa_status
    COMMAND_TYPE = lcmt_iiwa_command

    @staticmethod
    def status_fields(message) -> tuple[np.ndarray, np.ndarray, int]:
        """(q measured [rad], q' [rad/s], num_joints) of a decoded status."""
        return np.asarray(message.joint_position_measured), np.asarray(message.joint_velocity_estimated), \
            message.num_joints

    @staticmethod
    def command(utime: int, q: np.ndarray, tau: np.ndarray):
        """The command answering the status of ``utime``: its utime echoed, the measured q, the torque."""
        message = lcmt_iiwa_command()
        message.utime = utime
        message.num_joints = len(q)
        message.joint_position = list(q)
        message.num_torques = len(tau)
        message.joint_torque = list(tau)
        return message

    @staticmethod
    def command_fields(message, num_joints: int) -> tuple[int, np.ndarray, bool]:
        """(utime, torque, whether every size it declares is ``num_joints``) of a decoded command."""
        sizes = (message.num_torques, len(message.joint_torque), message.num_joints, len(message.joint_position))
        return message.utime, np.asarray(message.joint_torque, dtype=float), all(k == num_joints for k in sizes)


@dataclasses.dataclass
class Iiwa(DriverBehaviours, IiwaMessages):
    """``!Iiwa {...}``: the iiwa's messages and drake-iiwa-driver's behaviour: gravity compensation, a command
    expires after 0.05 s; no rate limit nor filter of its own."""

    command_expiry: float = 0.05  # [s] drake-iiwa-driver's
    status_channel: str = "IIWA_STATUS"  # the LCM channel of lcmt_iiwa_status (the arm publishes)
    command_channel: str = "IIWA_COMMAND"  # the LCM channel of lcmt_iiwa_command (the controller publishes)

    def validate(self, context: CheckContext) -> None:
        self.validate_behaviours(context)


@dataclasses.dataclass
class Direct(DriverSettings, IiwaMessages):
    """``!Direct {}`` (the default): no driver. The controller's torque reaches the actuation unchanged, in process
    and in ``afofc arm`` (the iiwa's messages; the arm's watchdog and brake still act there), so a run's numbers are
    those of the loop alone and lock-step equals it. ``gravity_compensation`` is here only so that a record written
    before the drivers applied in process (untagged, then an ``!Iiwa``) reads as it ran: the arm alone adds g(q)."""

    gravity_compensation: bool = False  # the arm's only (a record's): in process the torque passes unchanged
    status_channel: str = "IIWA_STATUS"  # the LCM channel of lcmt_iiwa_status (the arm publishes)
    command_channel: str = "IIWA_COMMAND"  # the LCM channel of lcmt_iiwa_command (the controller publishes)

    def validate(self, context: CheckContext) -> None:
        self.validate_common(context.prefix)


def add_iiwa_driver(*, config: Iiwa | Direct, builder: DiagramBuilder, lcm: DrakeLcmInterface,
                    status_lcm: DrakeLcmInterface, num_joints: int) -> DriverPorts:
    """``common.add_lcm_driver`` with the iiwa's messages, ``IiwaCommandReceiver`` (kTorqueOnly) and
    ``IiwaStatusSender``."""
    return add_lcm_driver(
        config=config, builder=builder, lcm=lcm, status_lcm=status_lcm, command_type=lcmt_iiwa_command,
        receiver=IiwaCommandReceiver(num_joints=num_joints, control_mode=IiwaControlMode.kTorqueOnly),
        status_type=lcmt_iiwa_status, sender=IiwaStatusSender(num_joints=num_joints),
        sender_inputs={"position_measured": ["position_measured", "position_commanded"],
                       "velocity": ["velocity_estimated"], "torque_commanded": ["torque_commanded"],
                       "torque_measured": ["torque_measured"]})
