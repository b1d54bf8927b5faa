"""A sampled, quantising position encoder (noise is added outside, by a Drake RandomSource)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from afofc_drake.validation import InputError, require_positive


def quantise(q, counts_per_rev: int) -> np.ndarray:
    """q rounded to the nearest encoder count [rad]; counts_per_rev = 0 passes q unchanged."""
    if counts_per_rev == 0:
        return np.asarray(q, dtype=float)
    step = 2 * np.pi / counts_per_rev
    return np.round(np.asarray(q, dtype=float) / step) * step


class Encoder(LeafSystem):
    """Samples q every ``sample_period``, rounds it to the encoder's counts, and hands it on ``delay_samples``
    samples late.

    Input ``q`` (n) [rad]. Discrete state: the last 1 + delay_samples readings (n each) [rad], newest first,
    all starting at ``q0``, and (with a delay) a copy of the oldest as a second group. Output ``q_measured``
    (n) [rad]: the oldest, piecewise constant between samples; a state output port (no Python call to read it).

    ``held_input``: the input is a discrete plant's q, which changes only at its steps, on the same ticks as the
    encoder's samples. Its step and the samples are then one event, so a sample would read the q of before the
    step: the encoder keeps one reading fewer and its output is the newest of the line, q itself rounded
    (through the input, no state) without a delay. The readings are then those of an encoder sampling just after
    each step (the plant's q held over the tick), the same numbers, with the plant's step as the sample.
    """

    def __init__(self, num_joints: int, counts_per_rev: int, sample_period: float, q0=None, delay_samples: int = 0,
                 held_input: bool = False):
        super().__init__()
        if counts_per_rev < 0:
            raise InputError(f"encoder.counts_per_rev must be >= 0, got {counts_per_rev}")
        if delay_samples < 0:
            raise InputError(f"encoder.delay_samples must be >= 0, got {delay_samples}")
        require_positive("encoder.sample_period", sample_period)
        self.counts_per_rev, self.n = counts_per_rev, num_joints
        self.q_port = self.DeclareVectorInputPort("q", num_joints)
        q0 = np.zeros(num_joints) if q0 is None else np.asarray(q0, dtype=float)
        if held_input:
            delay_samples -= 1  # the plant holds the newest reading
            if delay_samples < 0:
                self.DeclareVectorOutputPort("q_measured", num_joints, self._rounded,
                                             prerequisites_of_calc={self.q_port.ticket()})
                return
        readings = np.tile(quantise(q0, counts_per_rev), delay_samples + 1)
        index = self.DeclareDiscreteState(BasicVector(readings))
        self.DeclarePeriodicDiscreteUpdateEvent(sample_period, 0.0, self._sample)
        self.delayed = delay_samples > 0
        if self.delayed:
            index = self.DeclareDiscreteState(BasicVector(readings[-num_joints:]))
        self.DeclareStateOutputPort("q_measured", index)

    def _rounded(self, context, output):
        output.SetFromVector(quantise(self.q_port.Eval(context), self.counts_per_rev))

    def _sample(self, context, discrete_state):
        readings = context.get_discrete_state(0).get_value()
        newest = quantise(self.q_port.Eval(context), self.counts_per_rev)
        readings = np.concatenate([newest, readings[:-self.n]])
        discrete_state.set_value(0, readings)
        if self.delayed:
            discrete_state.set_value(1, readings[-self.n:])
