"""The arm's driver: ``driver:`` in a scenario is one message family, each a config dataclass beside its builder
(YAML tag = class name), as ``controller:`` is.

- ``!Iiwa`` (``iiwa.py``, the default): lcmt_iiwa_status / lcmt_iiwa_command on IIWA_STATUS / IIWA_COMMAND;
- ``!Panda`` (``panda.py``): lcmt_panda_status / lcmt_panda_command (torque mode) on PANDA_STATUS / PANDA_COMMAND,
  with the Franka's torque-rate limit.

Each has ``validate(context)``, ``status_fields``, ``command`` and ``command_fields`` (the message fields
the controller and the arm read and write), and a builder ``add_<name>_driver(*, config, builder, lcm, status_lcm,
num_joints) -> DriverPorts``. Only ``afofc arm`` and ``afofc control`` read this section.
"""

import typing

from afofc_drake.diagrams.drivers.common import STATUS, DriverPorts, DriverSettings
from afofc_drake.diagrams.drivers.iiwa import Iiwa, add_iiwa_driver
from afofc_drake.diagrams.drivers.panda import Panda, add_panda_driver
from afofc_drake.validation import CheckContext, InputError

DriverConfig = typing.Union[Iiwa, Panda]  # noqa: UP007 (pydrake's YAML)

BUILDERS = {Iiwa: add_iiwa_driver, Panda: add_panda_driver}


def validate_driver(config: DriverConfig, context: CheckContext) -> None:
    """The slot's check: one of its variants, then the variant's own ``validate(context)``."""
    if type(config) not in BUILDERS:
        raise InputError(f"{context.prefix} must be an !Iiwa or a !Panda, got {type(config).__name__}")
    config.validate(context)


def add_driver(*, config: DriverConfig, builder, lcm, status_lcm, num_joints: int) -> DriverPorts:
    """The blocks of ``config``'s message family (a validated config)."""
    return BUILDERS[type(config)](config=config, builder=builder, lcm=lcm, status_lcm=status_lcm,
                                  num_joints=num_joints)


__all__ = ["BUILDERS", "STATUS", "DriverConfig", "DriverPorts", "DriverSettings", "Iiwa", "Panda", "add_driver", "validate_driver"]
