"""``driver: !Panda {...}``: the Franka Panda's LCM messages (lcmt_panda_status / lcmt_panda_command), torque mode.

As drake-franka-driver in torque mode: the arm publishes lcmt_panda_status every tick (``PandaStatusSender``) and
applies lcmt_panda_command's ``joint_torque`` (``PandaCommandReceiver``, kTorque), limiting its rate of change as
libfranka does (``torque_rate_limit``, on the command before the gravity compensation the arm adds, as libfranka's
tau_J_d excludes gravity).
"""


import dataclasses

import numpy as np
from drake import lcmt_panda_command, lcmt_panda_status
from pydrake.lcm import DrakeLcmInterface
from pydrake.manipulation import PandaCommandReceiver, PandaControlMode, PandaStatusSender
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.drivers.common import DriverBehaviours, DriverPorts, add_lcm_driver
from afofc_drake.validation import CheckContext


@dataclasses.dataclass
class Panda(DriverBehaviours):
    """The Panda's messages (any num_joints: the messages carry it) and libfranka's / drake-franka-driver's
    behaviour: gravity compensation, the 1000 N m/s rate limit, the 100 Hz low-pass, a lost command reused and a
    stop after 20 in a row, a command older than 0.1 s expired to damping."""

    status_channel: str = "PANDA_STATUS"  # the LCM channel of lcmt_panda_status (the arm publishes)
    command_channel: str = "PANDA_COMMAND"  # the LCM channel of lcmt_panda_command (the controller publishes)
    # [s] the watchdog as a backstop at drake-franka-driver's expiry: libfranka has no age limit of its own, it reuses a
    # lost command and stops after lost_command_limit in a row (20 ms), which a 10 ms watchdog would pre-empt
    watchdog_age: float = 0.1
    torque_rate_limit: float = 1000.0  # [N m/s] libfranka's kMaxTorqueRate
    low_pass_cutoff: float = 100.0  # [Hz] libfranka's kDefaultCutoffFrequency
    lost_command_limit: int = 20  # libfranka: communication_constraints_violation after 20 lost in a row
    command_expiry: float = 0.1  # [s] drake-franka-driver's

    STATUS_TYPE = lcmt_panda_status
    COMMAND_TYPE = lcmt_panda_command

    def validate(self, context: CheckContext) -> None:
        self.validate_behaviours(context)

    @staticmethod
    def status_fields(message) -> tuple[np.ndarray, np.ndarray, int]:
        return np.asarray(message.joint_position), np.asarray(message.joint_velocity), message.num_joints

    @staticmethod
    def command(utime: int, q: np.ndarray, tau: np.ndarray):
        message = lcmt_panda_command()
        message.utime = utime
        message.num_joint_position = 0
        message.joint_position = []
        message.num_joint_velocity = 0
        message.joint_velocity = []
        message.num_joint_torque = len(tau)
        message.joint_torque = list(tau)
        message.control_mode_expected = int(PandaControlMode.kTorque)
        return message

    @staticmethod
    def command_fields(message, num_joints: int) -> tuple[int, np.ndarray, bool]:
        """(utime, torque, whether its sizes fit torque mode: num_joints torques, no positions nor velocities, as
        ``PandaCommandReceiver`` requires)."""
        ok = message.num_joint_torque == len(message.joint_torque) == num_joints and \
            message.num_joint_position == len(message.joint_position) == 0 and \
            message.num_joint_velocity == len(message.joint_velocity) == 0
        return message.utime, np.asarray(message.joint_torque, dtype=float), ok


def add_panda_driver(*, config: Panda, builder: DiagramBuilder, lcm: DrakeLcmInterface,
                     status_lcm: DrakeLcmInterface, num_joints: int) -> DriverPorts:
    """``common.add_lcm_driver`` with the Panda's messages, ``PandaCommandReceiver`` (kTorque) and
    ``PandaStatusSender``."""
    return add_lcm_driver(
        config=config, builder=builder, lcm=lcm, status_lcm=status_lcm, command_type=lcmt_panda_command,
        receiver=PandaCommandReceiver(num_joints=num_joints, control_mode=PandaControlMode.kTorque),
        status_type=lcmt_panda_status, sender=PandaStatusSender(num_joints=num_joints),
        sender_inputs={"position_measured": ["position_measured"], "velocity": ["velocity_measured"],
                       "torque_commanded": ["torque_commanded"], "torque_measured": ["torque_measured"]})
