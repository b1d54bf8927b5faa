"""Dynamics linear in the inertial parameters: the regressors of Slotine-Li adaptive control.

- ``two_link_regressor``: the planar two-link arm, linear in its point masses (plain numpy, closed form);
- ``InertialRegressor``: any arm, linear in the 10 inertial parameters of every link (Pinocchio's
  ``computeJointTorqueRegressor``), in Drake's velocity order.

The closed form:

With the link lengths l1, l2 known and the point masses p = (m1, m2) unknown (the ``TwoLinkArm``
model), M(q) a + C(q, q') v + G(q) = Y(q, q', v, a) p for any vectors a, v, where C is the
Christoffel-consistent Coriolis matrix (M' - 2C skew), the one Slotine and Li's proof needs:

    h = l1 l2 sin q2,   c = l1 l2 cos q2
    Y[:, 0] = (l1^2 a1 + g l1 cos q1,  0)
    Y[:, 1] = ((l1^2 + l2^2 + 2c) a1 + (l2^2 + c) a2 - h (q2' v1 + (q1' + q2') v2) + g (l1 cos q1 + l2 cos(q1 + q2)),
               (l2^2 + c) a1 + l2^2 a2 + h q1' v1 + g l2 cos(q1 + q2))

(g terms only for the vertical arm).
"""

import math

import numpy as np

from afofc_drake.models.two_link import TwoLinkArm


def christoffel_coriolis(arm: TwoLinkArm, q, v) -> np.ndarray:
    """The Christoffel C(q, q') [kg m^2/s]: C v equals the paper's C v, and M' - 2C is skew."""
    h = arm.m2 * arm.l1 * arm.l2 * math.sin(q[1])
    return np.array([[-h * v[1], -h * (v[0] + v[1])], [h * v[0], 0.0]])


def two_link_regressor(arm: TwoLinkArm, q, v, v_ref, a_ref) -> np.ndarray:
    """Y (2, 2) with M a_ref + C(q, v) v_ref + G = Y @ (m1, m2); only arm.l1, l2, vertical, g are read."""
    l1, l2 = arm.l1, arm.l2
    s2, c2 = math.sin(q[1]), math.cos(q[1])
    h, c = l1 * l2 * s2, l1 * l2 * c2
    g1 = g12 = 0.0
    if arm.vertical:
        g1, g12 = arm.g * math.cos(q[0]), arm.g * math.cos(q[0] + q[1])
    a1, a2 = a_ref
    r1, r2 = v_ref
    return np.array([
        [l1**2 * a1 + l1 * g1,
         (l1**2 + l2**2 + 2 * c) * a1 + (l2**2 + c) * a2 - h * (v[1] * r1 + (v[0] + v[1]) * r2) + l1 * g1 + l2 * g12],
        [0.0, (l2**2 + c) * a1 + l2**2 * a2 + h * v[0] * r1 + l2 * g12],
    ])


class InertialRegressor:
    """Any arm's dynamics as linear in its inertial parameters, from Pinocchio: Y(q, q', v, a) pi =
    M(q) a + C(q, q') v + g(q), pi the 10 parameters of every link (Pinocchio's ``toDynamicParameters``:
    m [kg], m c [kg m], the rotational inertia about the joint frame [kg m^2]) and C the Christoffel form,
    so that M' - 2C is skew.

    ``computeJointTorqueRegressor(q, u, a)`` is the regressor of M a + C(q, u) u + g. The Christoffel symbols
    are symmetric in their two lower indices, so h(u, w) = C(q, u) w is a symmetric bilinear form and
    h(q', v) = (h(q' + v, q' + v) - h(q' - v, q' - v)) / 4: two velocity-only regressors, whose g terms cancel.

    Vectors are in the Drake plant's velocity order: ``pin_to_drake_v[k]`` is the Drake index of Pinocchio's
    velocity k (``models.robots.Robot``).
    """

    def __init__(self, pin_model, pin_to_drake_v):
        import pinocchio as pin

        self._pin = pin
        self.model, self.data = pin_model, pin_model.createData()
        self.order = np.asarray(pin_to_drake_v, dtype=int)
        self.n = pin_model.nv
        self.zero = np.zeros(self.n)
        self._reordered = not np.array_equal(self.order, np.arange(self.n))  # most arms: the same order

    def parameters(self) -> np.ndarray:
        """pi (10 per link, Pinocchio's joint order) of the model: the true values for the plant's own model."""
        return np.concatenate([self.model.inertias[i].toDynamicParameters() for i in range(1, self.model.njoints)])

    def _raw(self, q, u, a) -> np.ndarray:
        """Pinocchio's regressor, in its own buffer (data.jointTorqueRegressor): the next call overwrites it."""
        return self._pin.computeJointTorqueRegressor(self.model, self.data, q, u, a)

    def __call__(self, q, v, v_ref, a_ref) -> np.ndarray:
        """Y (n, 10 n): rows in Drake's velocity order."""
        o = self.order
        q, v, v_ref, a_ref = (np.asarray(x, dtype=float) for x in (q, v, v_ref, a_ref))
        if self._reordered:
            q, v, v_ref, a_ref = q[o], v[o], v_ref[o], a_ref[o]
        inertial = self._raw(q, self.zero, a_ref).copy()
        plus = self._raw(q, v + v_ref, self.zero).copy()
        Y = inertial + (plus - self._raw(q, v - v_ref, self.zero)) / 4
        if not self._reordered:
            return Y
        out = np.empty_like(Y)
        out[o] = Y
        return out
