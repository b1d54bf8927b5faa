"""``!SquareWave`` (the default ``reference:``): the paper's square wave about the home posture through a critically
damped filter (Section V), as ``systems.SquareWaveReference`` builds it."""

import dataclasses

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.references.common import Envelope, ReferencePorts
from afofc_drake.laws.joint_scale import square_wave_peak_acceleration, square_wave_peak_velocity
from afofc_drake.systems.closed_form_reference import ClosedFormReference
from afofc_drake.systems.square_wave_reference import SquareWaveReference
from afofc_drake.validation import CheckContext, InputError, divides, require_divides, require_finite, require_positive


@dataclasses.dataclass
class SquareWave:
    """The reference: a square wave about the home posture through a critically damped filter."""

    period: float = 8.0  # [s] square-wave period: offset + amplitude on [0, T/2), offset - amplitude on [T/2, T)
    amplitude: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0])  # [rad] per joint
    offset: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])  # [rad] home posture, per joint
    wn: float = 2.0  # [rad/s] natural frequency of the critically damped filter

    PER_JOINT = ("amplitude", "offset")  # one entry applies to every joint

    def validate(self, context: CheckContext) -> None:
        """Its fields, their lengths (with ``context.num_joints``), and that a sampled loop's tick divides T/2."""
        prefix, num_joints = context.prefix, context.num_joints
        require_positive(f"{prefix}.period", self.period)
        require_positive(f"{prefix}.wn", self.wn)
        require_positive(f"{prefix}.amplitude", self.amplitude)
        require_finite(f"{prefix}.offset", self.offset)
        if num_joints is not None:
            for name in ("amplitude", "offset"):
                size = len(getattr(self, name))
                if size != num_joints:
                    raise InputError(f"{prefix}.{name} must have {num_joints} entries (one per joint) or 1, got {size}")
        if context.sample_period > 0:  # a sampled loop's tick divides T/2: no jump falls inside a tick
            require_divides("sampling.period", context.sample_period, self.period / 2, f"{prefix}.period / 2")


def add_square_wave(*, config: SquareWave, builder: DiagramBuilder, num_joints: int, sample_period: float = 0.0,
                    read_before_update: bool = False, log_period: float = 0.0, **_) -> ReferencePorts:
    """``SquareWaveReference`` ("reference"), and where a sampled loop logs between its ticks the closed form
    ("reference_closed_form") for the loggers: the sampled reference is exact only at the ticks."""
    reference = builder.AddNamedSystem("reference", SquareWaveReference(
        config, num_joints, sample_period=sample_period, read_before_update=read_before_update))
    logged = reference
    if sample_period > 0 and log_period > 0 and not divides(sample_period, log_period):
        logged = builder.AddNamedSystem("reference_closed_form", ClosedFormReference(config, num_joints))
    return ReferencePorts(q_desired=logged.GetOutputPort("q_desired"), v_desired=logged.GetOutputPort("v_desired"),
                          x_desired=reference.GetOutputPort("x_desired"),
                          a_desired=reference.GetOutputPort("a_desired"))


def square_wave_start(config: SquareWave, plant_config=None) -> np.ndarray:
    """[rad] q_d(0): the offset, where the filter starts at rest."""
    return np.asarray(config.offset, dtype=float)


def square_wave_envelope(config: SquareWave, plant_config=None) -> Envelope:
    """offset +- amplitude, and the filter's peak |q_d'| and |q_d''| for a jump of 2 amplitude."""
    offset, amplitude = np.asarray(config.offset, dtype=float), np.asarray(config.amplitude, dtype=float)
    return Envelope(offset - amplitude, offset + amplitude, square_wave_peak_velocity(amplitude, config.wn),
                    square_wave_peak_acceleration(amplitude, config.wn))


def square_wave_period(config: SquareWave, plant_config=None) -> float:
    """[s] the square wave's period."""
    return float(config.period)
