"""The high-gain observer of eq. (13) as matrices, and its discretisation for the control tick (Drake-free).

    e_hat' = A e_hat + B e1,   A = [[-H1/eps, I], [-H2/eps^2, 0]],   B = [[H1/eps], [H2/eps^2]]

Two discrete forms, each a step that reads this tick's sample e1[k] (direct feedthrough: the controller updates its
estimate with the sample and computes its torque from the update within the tick):

- ``zoh``: the exact zero-order-hold map, e_hat[k] = Ad e_hat[k-1] + Bd e1[k] (Ad = exp(A h)). At eps near the tick
  h its velocity row is close to a finite difference: one encoder count becomes a velocity spike of about
  count * H2 h / eps^2.
- ``tustin``: the bilinear map s = (2/h)(z - 1)/(z + 1) (Dabroom & Khalil 1999), e_hat[k] = Ad e_hat[k-1] +
  Bt (e1[k] + e1[k-1]) with Ad = (I - A h/2)^-1 (I + A h/2), Bt = (I - A h/2)^-1 B h/2. Its velocity row keeps the
  continuous transfer function's zero at infinity as a zero at z = -1: the tick's alternating noise (a count read
  back and forth) reaches the velocity estimate not at all, and its stable poles stay stable for every eps > 0.

A Tustin step needs the previous sample; as a state-space system with state z[k] = e_hat[k] - Bt e1[k] that is
(``tustin_system``): output e_hat[k] = z + Bt e1[k], update z <- Ad z + (Ad + I) Bt e1[k].
"""

import numpy as np

DISCRETISATIONS = ("zoh", "tustin")


def observer_matrices(H1: np.ndarray, H2: np.ndarray, eps: float) -> tuple[np.ndarray, np.ndarray]:
    """(A (2n x 2n), B (2n x n)) of eq. (13): e_hat = (e1_hat [rad], e2_hat [rad/s]), input e1 [rad], eps [s]."""
    H1, H2 = np.asarray(H1, dtype=float), np.asarray(H2, dtype=float)
    n = H1.shape[0]
    A = np.block([[-H1 / eps, np.eye(n)], [-H2 / eps**2, np.zeros((n, n))]])
    B = np.vstack([H1 / eps, H2 / eps**2])
    return A, B


def tustin(A: np.ndarray, B: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """(Ad, Bt): the bilinear map of x' = A x + B u at the period h [s], x[k] = Ad x[k-1] + Bt (u[k] + u[k-1])."""
    inverse = np.linalg.inv(np.eye(A.shape[0]) - A * h / 2)
    return inverse @ (np.eye(A.shape[0]) + A * h / 2), inverse @ B * (h / 2)


def tustin_system(A: np.ndarray, B: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(Ad, Bz, C, D) of the Tustin step as a discrete state-space system with state z = x - Bt u: z <- Ad z + Bz u,
    y = C z + D u = x[k] (C = I, D = Bt, Bz = (Ad + I) Bt)."""
    Ad, Bt = tustin(A, B, h)
    return Ad, (Ad + np.eye(A.shape[0])) @ Bt, np.eye(A.shape[0]), Bt


def tustin_pole(s: complex, h: float) -> complex:
    """The bilinear map of a continuous pole s [1/s] at the period h [s]: z = (1 + s h/2) / (1 - s h/2)."""
    return (1 + s * h / 2) / (1 - s * h / 2)


def continuous_poles(h1: float, h2: float, eps: float) -> np.ndarray:
    """[1/s] one joint's observer poles, the roots of eps^2 s^2 + h1 eps s + h2."""
    return np.roots([eps**2, h1 * eps, h2])
