"""What the two message families share: the driver's settings, and the ports its builder hands the arm."""


import dataclasses

from pydrake.systems.framework import InputPort, OutputPort

from afofc_drake.validation import InputError, require_nonnegative, require_positive


@dataclasses.dataclass
class DriverSettings:
    """The fields every driver has (``Iiwa`` and ``Panda`` add their channels and their own)."""

    watchdog_age: float = 0.01  # [s] a command older than this at a tick latches a fault (a real arm's cycle time)
    brake_time: float = 1.0  # [s] how long a faulted arm holds its brake before it exits
    brake_damping: float = 10.0  # [N m s/rad] the brake's joint damping: tau = -brake_damping q'
    gravity_compensation: bool = True  # add g(q) to the commanded torque, as the real drivers do in torque mode

    def validate_common(self, prefix: str) -> None:
        require_positive(f"{prefix}.watchdog_age", self.watchdog_age)
        require_nonnegative(f"{prefix}.brake_time", self.brake_time)
        require_nonnegative(f"{prefix}.brake_damping", self.brake_damping)
        if not isinstance(self.gravity_compensation, bool):
            raise InputError(f"{prefix}.gravity_compensation must be true or false, got {self.gravity_compensation!r}")
        for name in ("status_channel", "command_channel"):
            if not getattr(self, name):
                raise InputError(f"{prefix}.{name} must not be empty")


@dataclasses.dataclass
class DriverPorts:
    """A driver's blocks in the arm's diagram: where the validated command comes out, where the status goes in."""

    commanded_torque: OutputPort  # (n) [N m] the latest valid command's torque (zero before the first)
    status_inputs: dict[str, list[InputPort]]  # the inputs each arm signal of ``STATUS`` feeds
    subscriber: object  # LcmSubscriberSystem of the command channel (on the arm's own, validated bus)
    publisher: object  # LcmPublisherSystem of the status channel (forced publish only: the arm sends at its ticks)


# The arm signals a status carries: position_measured (the encoder's q), velocity (the plant's q'), torque_commanded
# (the command as applied, before gravity compensation), torque_measured (what the plant receives).
STATUS = ("position_measured", "velocity", "torque_commanded", "torque_measured")
