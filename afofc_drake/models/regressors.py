"""The planar two-link arm's dynamics as linear in its masses: the Slotine-Li regressor. Plain numpy.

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
