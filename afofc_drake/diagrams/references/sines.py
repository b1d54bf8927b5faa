"""``!Sines``: a sum of sines per joint about an offset, q_d, q_d' and q_d'' in closed form (Drake's ``Sine``).

    q_d(t) = offset + sum_k A_k sin(2 pi f_k t + phi_k)        [rad], A_k [rad], f_k [Hz], phi_k [rad]

The arm starts at rest at q_d(0), so q_d'(0) = sum_k 2 pi f_k A_k cos(phi_k) must vanish on every joint: the
default phase pi/2 makes each component a cosine, which starts at rest at offset + sum_k A_k (the check names
a joint whose q_d'(0) does not vanish). The natural period is the slowest component's, 1 / min_k f_k.
"""

import dataclasses
import math

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import AffineSystem, Multiplexer, Sine

from afofc_drake.diagrams.references.common import Envelope, ReferencePorts, add_time_based, check_within_limits
from afofc_drake.validation import CheckContext, InputError, require_finite, require_positive

# |q_d'(0)| at most this share of sum_k 2 pi f_k |A_k| is at rest: a phase written to 4 decimals (1.5708 for pi/2, off
# by 3.7e-6 rad) passes, one that is 0.01 rad off (a start at 1 % of the peak speed) does not.
REST_SHARE = 1e-4  # [-]


@dataclasses.dataclass
class SineComponent:
    amplitude: list[float] = dataclasses.field(default_factory=lambda: [0.1])  # [rad] per joint (one: every joint)
    frequency: float = 0.25  # [Hz]
    phase: list[float] = dataclasses.field(default_factory=lambda: [math.pi / 2])  # [rad] per joint; pi/2: a cosine


@dataclasses.dataclass
class Sines:
    """A sum of sines per joint about ``offset``."""

    offset: list[float] = dataclasses.field(default_factory=list)  # [rad] per joint; [] = the arm's home posture
    components: list[SineComponent] = dataclasses.field(default_factory=lambda: [SineComponent()])

    PER_JOINT = ()  # its one-entry lists (the offset, each component's amplitude and phase) are ``sized``

    def sized(self, num_joints: int) -> "Sines":
        """One-entry lists (the offset, each component's amplitude and phase) repeated for every joint."""
        def grow(values):
            return list(values) * num_joints if len(values) == 1 and num_joints != 1 else list(values)
        return dataclasses.replace(self, offset=grow(self.offset), components=[
            dataclasses.replace(c, amplitude=grow(c.amplitude), phase=grow(c.phase)) for c in self.components])

    def validate(self, context: CheckContext) -> None:
        """Its fields, their lengths and the rest at t = 0 (with ``context.num_joints``), then (with
        ``context.plant``) the joint limits."""
        prefix, num_joints = context.prefix, context.num_joints
        if not self.components:
            raise InputError(f"{prefix}.components must hold at least one sine")
        require_finite(f"{prefix}.offset", self.offset)
        for k, c in enumerate(self.components):
            where = f"{prefix}.components[{k}]"
            require_finite(f"{where}.amplitude", c.amplitude)
            require_positive(f"{where}.frequency", c.frequency)
            require_finite(f"{where}.phase", c.phase)
            if num_joints is not None:
                for name in ("amplitude", "phase"):
                    if len(getattr(c, name)) != num_joints:
                        raise InputError(f"{where}.{name} must have {num_joints} entries (one per joint) or 1, got "
                                         f"{len(getattr(c, name))}")
        if num_joints is not None and len(self.offset) != num_joints:
            raise InputError(f"{prefix}.offset must have {num_joints} entries (one per joint) or 1, got "
                             f"{len(self.offset)}")
        if num_joints is not None:
            v0 = sum(2 * np.pi * c.frequency * np.asarray(c.amplitude) * np.cos(c.phase) for c in self.components)
            peak = sum(2 * np.pi * c.frequency * np.abs(np.asarray(c.amplitude)) for c in self.components)
            moving = np.flatnonzero(np.abs(v0) > REST_SHARE * peak)
            if moving.size:
                j = int(moving[0])
                raise InputError(f"{prefix}.components: q_d'(0) = {v0[j]:.4g} rad/s on joint {j + 1}, but the arm "
                                 f"starts at rest (|q_d'(0)| <= {REST_SHARE * peak[j]:.3g} rad/s); give phases whose "
                                 "sines start at rest: pi/2 (1.5708) or -pi/2 (-1.5708), a cosine")
        if context.plant is not None:
            self._check_plant(context.plant, prefix)

    def _check_plant(self, plant_config, prefix: str) -> None:
        envelope = sines_envelope(self)
        check_within_limits(prefix, plant_config, [sines_start(self), envelope.q_min, envelope.q_max], envelope,
                            names=["q_d(0)", "the lowest q_d (offset - sum |A_k|)", "the highest q_d (offset + sum |A_k|)"])


def _stacked(config: Sines):
    amplitude = np.concatenate([c.amplitude for c in config.components]).astype(float)
    omega = np.concatenate([[2 * np.pi * c.frequency] * len(c.amplitude) for c in config.components])
    phase = np.concatenate([c.phase for c in config.components]).astype(float)
    return amplitude, omega, phase


def add_sines(*, config: Sines, builder: DiagramBuilder, num_joints: int, sample_period: float = 0.0,
              read_before_update: bool = False, **_) -> ReferencePorts:
    """One ``Sine`` of every component's every joint (value, first and second derivative), summed per joint
    with the offset by a stateless AffineSystem into (q_d, q_d', q_d'') (3n): C++ blocks only."""
    n, count = num_joints, len(config.components)
    amplitude, omega, phase = _stacked(config)
    inner = DiagramBuilder()
    sine = inner.AddNamedSystem("sines", Sine(amplitude, omega, phase))
    total = np.kron(np.eye(3), np.tile(np.eye(n), count))  # (3n, 3 K n): each derivative summed over the components
    combine = inner.AddNamedSystem("sum", AffineSystem(
        A=np.zeros((0, 0)), B=np.zeros((0, 3 * count * n)), f0=np.zeros(0), C=np.zeros((3 * n, 0)), D=total,
        y0=np.concatenate([config.offset, np.zeros(2 * n)])))
    stack = inner.AddNamedSystem("stack", Multiplexer([count * n] * 3))
    for i in range(3):
        inner.Connect(sine.get_output_port(i), stack.get_input_port(i))
    inner.Connect(stack.get_output_port(), combine.get_input_port())
    inner.ExportOutput(combine.get_output_port(), "qva")
    source = Diagram()
    inner.BuildInto(source)
    return add_time_based(source=source, builder=builder, num_joints=n, sample_period=sample_period,
                          read_before_update=read_before_update)


def sines_value(config: Sines, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Closed form (q_d, q_d', q_d'') at times ``t`` (T), each (T, n)."""
    t = np.asarray(t, dtype=float)[:, None]
    q = np.asarray(config.offset, dtype=float) + 0 * t
    v, a = 0 * q, 0 * q
    for c in config.components:
        w, A, phi = 2 * np.pi * c.frequency, np.asarray(c.amplitude, dtype=float), np.asarray(c.phase, dtype=float)
        q = q + A * np.sin(w * t + phi)
        v = v + A * w * np.cos(w * t + phi)
        a = a - A * w**2 * np.sin(w * t + phi)
    return q, v, a


def sines_start(config: Sines, plant_config=None) -> np.ndarray:
    return sines_value(config, [0.0])[0][0]


def sines_envelope(config: Sines, plant_config=None) -> Envelope:
    """Bounds: offset +- sum_k |A_k|, sum_k |A_k| w_k and sum_k |A_k| w_k^2 (reached when the components line up)."""
    offset = np.asarray(config.offset, dtype=float)
    reach = sum(np.abs(np.asarray(c.amplitude, dtype=float)) for c in config.components)
    speed = sum(np.abs(np.asarray(c.amplitude, dtype=float)) * 2 * np.pi * c.frequency for c in config.components)
    accel = sum(np.abs(np.asarray(c.amplitude, dtype=float)) * (2 * np.pi * c.frequency) ** 2
                for c in config.components)
    return Envelope(offset - reach, offset + reach, speed, accel)


def sines_period(config: Sines, plant_config=None) -> float:
    """[s] the slowest component's period, 1 / min_k f_k."""
    return 1.0 / min(c.frequency for c in config.components)
