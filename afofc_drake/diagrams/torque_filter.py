"""The optional torque filter, between the controller slot and the actuation: a first-order low-pass on the
commanded torque (docs: smooth torque). Off by default (``time_constant: 0``), so a scenario without it builds
no block and its numbers do not change.

    continuous (sampling.period = 0):  T tau_f' = tau - tau_f
    sampled at h:                      tau_f[k] = a tau_f[k-1] + (1 - a) tau[k],  a = exp(-h / T)

The sampled form is the continuous one's exact step for a torque held over the tick, with the tick's own torque
passed through at once (a direct feedthrough, no added tick of delay): a discrete ``LinearSystem`` with state
tau_f[k-1], A = a I, B = (1 - a) I, C = a I, D = (1 - a) I. Both start at zero torque, as the controllers do.
"""

import dataclasses
import math

import numpy as np
from pydrake.systems.framework import DiagramBuilder, OutputPort
from pydrake.systems.primitives import LinearSystem

from afofc_drake.validation import CheckContext, require_nonnegative


@dataclasses.dataclass
class TorqueFilterConfig:
    """``torque_filter: {time_constant: T}``: a first-order low-pass on the controller's torque (0 = none)."""

    time_constant: float = 0.0  # [s] T; 0 = no filter (the cut-off is 1 / (2 pi T) Hz)

    def validate(self, context: CheckContext) -> None:
        require_nonnegative(context.field("time_constant"), self.time_constant)

    @property
    def active(self) -> bool:
        return self.time_constant > 0


def torque_filter_matrices(time_constant: float, num_joints: int, sample_period: float):
    """(A, B, C, D) of the filter: continuous for ``sample_period`` 0, else the exact step with feedthrough."""
    eye = np.eye(num_joints)
    if sample_period == 0:
        return -eye / time_constant, eye / time_constant, eye, 0 * eye
    a = math.exp(-sample_period / time_constant)
    return a * eye, (1 - a) * eye, a * eye, (1 - a) * eye


def add_torque_filter(*, config: TorqueFilterConfig, builder: DiagramBuilder, tau: OutputPort,
                      sample_period: float) -> OutputPort:
    """Block ``torque_filter`` (a ``LinearSystem``) fed by ``tau`` when the filter is on; returns its output, or
    ``tau`` unchanged when it is off."""
    if not config.active:
        return tau
    A, B, C, D = torque_filter_matrices(config.time_constant, tau.size(), sample_period)
    block = builder.AddNamedSystem("torque_filter", LinearSystem(A, B, C, D, sample_period))
    builder.Connect(tau, block.get_input_port())
    return block.get_output_port()
