"""Summarises a large parameter vector (Theta, 1250 entries) for logging."""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import LeafSystem


def parameter_summary(theta) -> np.ndarray:
    """(||theta||_F, min theta, max theta): the norm as ``np.linalg.norm`` forms it for a vector, sqrt(theta . theta),
    without its checks (this runs at every log sample)."""
    theta = np.asarray(theta).ravel()
    return np.array([math.sqrt(theta.dot(theta)), theta.min(), theta.max()])


class ParameterMonitor(LeafSystem):
    """Input ``theta`` (m). Output ``summary`` (3): Frobenius norm, minimum and maximum [unit of theta].

    Logging three numbers instead of 1250 keeps logs small; the min/max show the projection box holds.
    """

    def __init__(self, size: int):
        super().__init__()
        self.theta_port = self.DeclareVectorInputPort("theta", size)
        self.DeclareVectorOutputPort(
            "summary", 3, lambda c, o: o.SetFromVector(parameter_summary(self.theta_port.Eval(c))))
