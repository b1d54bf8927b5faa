"""The sensing part: the plant's q as the controller reads it, ideal or through an encoder.

Contract: in, the plant's state port (2n); out, the measured q (n) [rad]. Velocity is never
measured here: a state-feedback controller reads it from the plant through its own block.
"""

import dataclasses

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.systems.framework import DiagramBuilder, OutputPort
from pydrake.systems.primitives import MatrixGain, RandomSource, ZeroOrderHold

from afofc_drake.diagrams.concatenation import add_concatenation
from afofc_drake.systems.encoder import Encoder
from afofc_drake.validation import CheckContext, InputError, require_nonnegative, require_positive


@dataclasses.dataclass
class EncoderConfig:
    """The encoder between the plant's q and the controller: quantisation, noise and delay (ideal by default)."""

    counts_per_rev: int = 0  # [counts/rev] quantisation of the measured q; 0 = none
    noise_std: float = 0.0  # [rad] standard deviation of additive Gaussian noise; 0 = none
    seed: int = 0  # noise seed
    sample_period: float = 0.001  # [s] encoder sampling when quantisation, noise or delay is on
    delay_samples: int = 0  # [samples] the controller reads each reading this many samples late; 0 = none

    def validate(self, context: CheckContext) -> None:
        if not (isinstance(self.counts_per_rev, int) and self.counts_per_rev >= 0):
            raise InputError(f"{context.field('counts_per_rev')} must be an integer >= 0 (0 = no quantisation), got "
                             f"{self.counts_per_rev!r}")
        require_nonnegative(context.field("noise_std"), self.noise_std)
        require_positive(context.field("sample_period"), self.sample_period)
        if not (isinstance(self.delay_samples, int) and self.delay_samples >= 0):
            raise InputError(f"{context.field('delay_samples')} must be an integer >= 0, got {self.delay_samples!r}")

    @property
    def ideal(self) -> bool:
        return self.counts_per_rev == 0 and self.noise_std == 0.0 and self.delay_samples == 0


def add_sensing(*, config: EncoderConfig, builder: DiagramBuilder, state: OutputPort, q0: np.ndarray,
                sample_period: float = 0.0, held_by_plant: bool = False) -> tuple[OutputPort, dict[str, np.ndarray]]:
    """Blocks ``position_sensor`` [, ``encoder`` (sampled, quantising, starting at q0) [, ``encoder_noise``,
    ``noisy_position_inputs``, ``noisy_position``]]; returns the measured-q port, and the initial values
    (block name -> value) that the root context must be given (``ClosedLoop.set_initial_values``).

    A sampled-data controller (``sample_period`` > 0) always reads q through the encoder, sampled at
    its tick (``encoder.sample_period`` is then the controller's period). An ideal encoder there is
    Drake's ZeroOrderHold (C++), holding q0 until its first sample at t = 0. ``state``: the plant's (q, q').

    ``held_by_plant``: ``state`` is a discrete plant's, stepped at the controller's ticks and held in between (its
    step and the encoder's samples are one event): the ideal encoder is then the plant's q itself, with no hold,
    and a quantising or delaying one takes its sample from the step (``Encoder``'s ``held_input``). The readings
    are those of an encoder sampling each step's q just after it (docs: the tick's order)."""
    encoder, state_port, n = config, state, state.size() // 2
    add = builder.AddNamedSystem
    position_sensor = add("position_sensor", MatrixGain(np.hstack([np.eye(n), np.zeros((n, n))])))
    builder.Connect(state_port, position_sensor.get_input_port())
    q_port = position_sensor.get_output_port()
    if encoder.ideal and (sample_period == 0 or held_by_plant):
        return q_port, {}
    if encoder.ideal:
        hold = add("encoder", ZeroOrderHold(sample_period, n))
        builder.Connect(q_port, hold.get_input_port())
        return hold.get_output_port(), {"encoder": np.asarray(q0, dtype=float)}
    period = sample_period or encoder.sample_period
    sampled = add("encoder", Encoder(n, encoder.counts_per_rev, period, q0=q0, delay_samples=encoder.delay_samples,
                                     held_input=held_by_plant))
    builder.Connect(q_port, sampled.get_input_port())
    q_port = sampled.get_output_port()
    if encoder.noise_std > 0:
        noise = add("encoder_noise", RandomSource(RandomDistribution.kGaussian, n, period))
        # q + noise_std w as a MatrixGain of (q, w): unlike Gain and Adder, its output does not depend on time, so
        # what a sampled controller computes from it stays cached between ticks.
        inputs = add_concatenation(builder=builder, name="noisy_position_inputs", sizes=[n, n])
        noisy = add("noisy_position", MatrixGain(np.hstack([np.eye(n), encoder.noise_std * np.eye(n)])))
        builder.Connect(q_port, inputs.get_input_port(0))
        builder.Connect(noise.get_output_port(), inputs.get_input_port(1))
        builder.Connect(inputs.get_output_port(), noisy.get_input_port())
        q_port = noisy.get_output_port()
    return q_port, {}
