"""Joint friction, viscous plus smoothed Coulomb: tau_f = -(b v + c tanh(v / v0))."""

import numpy as np


def friction_torque(v, viscous, coulomb, velocity_scale: float) -> np.ndarray:
    """[N m] the friction torque on each joint at velocity v [rad/s] (opposing the motion): b [N m s/rad],
    c [N m], v0 [rad/s]. Empty b or c: that part is zero."""
    v = np.asarray(v, dtype=float)
    tau = np.zeros_like(v)
    if len(viscous):
        tau -= np.asarray(viscous, dtype=float) * v
    if len(coulomb):
        tau -= np.asarray(coulomb, dtype=float) * np.tanh(v / velocity_scale)
    return tau
