"""What the two message families share: the driver's settings, and the ports its builder hands the arm."""


import dataclasses

from pydrake.lcm import DrakeLcmInterface
from pydrake.systems.framework import DiagramBuilder, InputPort, LeafSystem, OutputPort, TriggerType
from pydrake.systems.lcm import LcmPublisherSystem, LcmSubscriberSystem

from afofc_drake.validation import InputError, require_nonnegative, require_positive


@dataclasses.dataclass
class DriverSettings:
    """The fields every driver has (``Direct``, ``Iiwa`` and ``Panda`` add their channels and their own)."""

    watchdog_age: float = 0.01  # [s] a command older than this at a tick latches a fault (a real arm's cycle time)
    brake_time: float = 1.0  # [s] how long a faulted arm holds its brake before it exits
    brake_damping: float = 10.0  # [N m s/rad] the brake's joint damping (and the expiry's): tau = -brake_damping q'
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
class CommandLossConfig:
    """``driver.command_loss: {share, seed}``: commands lost on purpose (a test's, a study's), the same ticks in
    process and in the arm, so that the lost-command policy and the expiry act in any run."""

    share: float = 0.0  # [-] the share of ticks whose command is lost, each independently (0: none)
    seed: int = 0  # the loss's random generator seed (the same ticks for the same seed)

    def validate(self, context) -> None:
        if not 0 <= self.share < 1:
            raise InputError(f"{context.field('share')} must be in [0, 1), got {self.share!r}")
        if not isinstance(self.seed, int) or self.seed < 0:
            raise InputError(f"{context.field('seed')} must be an integer >= 0, got {self.seed!r}")


@dataclasses.dataclass
class DriverBehaviours(DriverSettings):
    """What a real torque-mode driver does to the command (``chain.add_driver_chain``), in the order it does it:
    reuse a lost command and stop after too many in a row, expire an old one to damping, low-pass filter it, limit
    its rate, add gravity compensation; or brake. ``Iiwa`` and ``Panda`` set their drivers' defaults."""

    torque_rate_limit: float = float("inf")  # [N m/s] the largest change of the command a second (.inf: none)
    low_pass_cutoff: float = 0.0  # [Hz] the first-order low-pass' cut-off (libfranka's form; 0: none)
    lost_command_limit: int = 0  # stop (the brake) after this many ticks in a row without a command (0: never)
    command_expiry: float = 0.0  # [s] a command older than this gives way to damping + gravity compensation (0: never)
    command_loss: CommandLossConfig = dataclasses.field(default_factory=CommandLossConfig)

    def validate_behaviours(self, context) -> None:
        self.validate_common(context.prefix)
        if not self.torque_rate_limit > 0:
            raise InputError(f"{context.field('torque_rate_limit')} must be > 0 (.inf: none), got "
                             f"{self.torque_rate_limit!r}")
        require_nonnegative(context.field("low_pass_cutoff"), self.low_pass_cutoff)
        if not isinstance(self.lost_command_limit, int) or self.lost_command_limit < 0:
            raise InputError(f"{context.field('lost_command_limit')} must be an integer >= 0, got "
                             f"{self.lost_command_limit!r}")
        require_nonnegative(context.field("command_expiry"), self.command_expiry)
        self.command_loss.validate(context.at("command_loss"))
        if context.sample_period <= 0:
            raise InputError(f"{context.prefix} (a driver) runs at the controller's tick: set sampling.period "
                             "(e.g. 0.001), or driver: !Direct {} for none")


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


def add_lcm_driver(*, config: DriverSettings, builder: DiagramBuilder, lcm: DrakeLcmInterface,
                   status_lcm: DrakeLcmInterface, command_type, receiver: LeafSystem, status_type,
                   sender: LeafSystem, sender_inputs: dict[str, list[str]]) -> DriverPorts:
    """Blocks ``command_subscriber`` (``command_type`` on ``lcm``, the arm's validated commands), ``command_receiver``
    (``receiver``, reading the measured q), ``status_sender`` (``sender``, whose inputs ``sender_inputs`` names per
    arm signal of ``STATUS``) and ``status_publisher`` (``status_type`` on ``status_lcm``, forced publish only: the
    arm sends at its ticks). Both message families are built this way, with Drake's C++ serializers."""
    add = builder.AddNamedSystem
    subscriber = add("command_subscriber", LcmSubscriberSystem.Make(
        channel=config.command_channel, lcm_type=command_type, lcm=lcm, use_cpp_serializer=True))
    receiver = add("command_receiver", receiver)
    builder.Connect(subscriber.get_output_port(), receiver.get_input_port(0))
    sender = add("status_sender", sender)
    publisher = add("status_publisher", LcmPublisherSystem.Make(
        channel=config.status_channel, lcm_type=status_type, lcm=status_lcm,
        publish_triggers={TriggerType.kForced}, use_cpp_serializer=True))
    builder.Connect(sender.get_output_port(), publisher.get_input_port())
    inputs = {name: [sender.GetInputPort(port) for port in sender_inputs[name]] for name in STATUS}
    inputs["position_measured"].append(receiver.GetInputPort("position_measured"))
    return DriverPorts(commanded_torque=receiver.GetOutputPort("torque"), status_inputs=inputs, subscriber=subscriber,
                       publisher=publisher)
