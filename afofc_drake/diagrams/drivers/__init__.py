"""The arm's driver: ``driver:`` in a scenario is one message family, each a config dataclass beside its builder
(YAML tag = class name), as ``controller:`` is.

- ``!Direct`` (``iiwa.py``, the default): no driver, the torque passes unchanged (the iiwa's messages in ``afofc
  arm``), so a run is the loop alone;
- ``!Iiwa`` (``iiwa.py``): lcmt_iiwa_status / lcmt_iiwa_command on IIWA_STATUS / IIWA_COMMAND, drake-iiwa-driver's
  behaviour (gravity compensation, a command expires after 0.05 s);
- ``!Panda`` (``panda.py``): lcmt_panda_status / lcmt_panda_command (torque mode) on PANDA_STATUS / PANDA_COMMAND,
  libfranka's and drake-franka-driver's behaviour (the 1000 N m/s rate limit, the 100 Hz low-pass, a lost command
  reused and a stop after 20 in a row, expiry after 0.1 s).

The behaviours are one chain of blocks (``chain.add_driver_chain``), built in the in-process loop after the
controller's torque and in ``afofc arm`` after the command receiver: a run, a sweep, a tune and the arm see the same
driver.

Each has ``validate(context)``, ``status_fields``, ``command`` and ``command_fields`` (the message fields
the controller and the arm read and write), and a builder ``add_<name>_driver(*, config, builder, lcm, status_lcm,
num_joints) -> DriverPorts`` (the messages: ``afofc arm`` and ``afofc control``).
"""

import typing

from afofc_drake.diagrams.drivers.chain import DriverChain, DriverCounts, add_driver_chain
from afofc_drake.diagrams.drivers.common import STATUS, CommandLossConfig, DriverBehaviours, DriverPorts, DriverSettings
from afofc_drake.diagrams.drivers.iiwa import Direct, Iiwa, add_iiwa_driver
from afofc_drake.diagrams.drivers.panda import Panda, add_panda_driver
from afofc_drake.validation import CheckContext, InputError

# An untagged mapping reads as the first, the default: a record written before the drivers applied in process (an
# untagged !Iiwa then) names only !Direct's fields, and runs as it ran (in process the torque unchanged, in the arm
# its gravity compensation).
DriverConfig = typing.Union[Direct, Iiwa, Panda]  # noqa: UP007 (pydrake's YAML)

BUILDERS = {Direct: add_iiwa_driver, Iiwa: add_iiwa_driver, Panda: add_panda_driver}


def validate_driver(config: DriverConfig, context: CheckContext) -> None:
    """The slot's check: one of its variants, then the variant's own ``validate(context)``."""
    if type(config) not in BUILDERS:
        raise InputError(f"{context.prefix} must be a !Direct, an !Iiwa or a !Panda, got {type(config).__name__}")
    config.validate(context)


def add_driver(*, config: DriverConfig, builder, lcm, status_lcm, num_joints: int) -> DriverPorts:
    """The blocks of ``config``'s message family (a validated config)."""
    return BUILDERS[type(config)](config=config, builder=builder, lcm=lcm, status_lcm=status_lcm,
                                  num_joints=num_joints)


__all__ = ["BUILDERS", "STATUS", "CommandLossConfig", "Direct", "DriverBehaviours", "DriverChain", "DriverConfig",
           "DriverCounts", "DriverPorts", "DriverSettings", "Iiwa", "Panda", "add_driver", "add_driver_chain",
           "validate_driver"]
