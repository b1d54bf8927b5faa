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
    """Samples q every ``sample_period`` and rounds it to the encoder's counts.

    Input ``q`` (n) [rad]. Discrete state: the last reading (n) [rad], starting at ``q0``.
    Output ``q_measured`` (n) [rad], piecewise constant between samples.
    """

    def __init__(self, num_joints: int, counts_per_rev: int, sample_period: float, q0=None):
        super().__init__()
        if counts_per_rev < 0:
            raise InputError(f"encoder.counts_per_rev must be >= 0, got {counts_per_rev}")
        require_positive("encoder.sample_period", sample_period)
        self.counts_per_rev = counts_per_rev
        self.q_port = self.DeclareVectorInputPort("q", num_joints)
        q0 = np.zeros(num_joints) if q0 is None else np.asarray(q0, dtype=float)
        index = self.DeclareDiscreteState(BasicVector(quantise(q0, counts_per_rev)))
        self.DeclarePeriodicDiscreteUpdateEvent(sample_period, 0.0, self._sample)
        self.DeclareStateOutputPort("q_measured", index)

    def _sample(self, context, discrete_state):
        discrete_state.set_value(0, quantise(self.q_port.Eval(context), self.counts_per_rev))
