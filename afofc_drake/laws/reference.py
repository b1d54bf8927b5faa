"""The reference's closed form: a square wave through a critically damped second-order filter (Section V)."""

import numpy as np


def filtered_square_wave(t, params, derivative: bool = False) -> np.ndarray:
    """Closed form q_d(t) (len(t), n) [rad]: offset plus the filter's step responses summed over the jumps.

    ``derivative=True``: q_d'(t) [rad/s] instead (each step response's derivative wn^2 tau e^(-wn tau)).
    """
    t = np.asarray(t, dtype=float)
    wn, half = params.wn, params.period / 2
    jumps = int(np.floor(t.max() / half)) + 1 if t.size else 0
    # One column per jump k at t_k = k T/2: +1 first, then -2, +2, ... (all at once: the loggers call this
    # for a single t at every publish).
    k = np.arange(jumps)
    sizes = np.where(k == 0, 1.0, np.where(k % 2 == 1, -2.0, 2.0))
    tau = np.maximum(t[:, None] - k * half, 0.0)  # zero before each jump, where both responses vanish
    decay = np.exp(-wn * tau)
    response = wn**2 * tau * decay if derivative else 1 - (1 + wn * tau) * decay
    unit = response @ sizes
    offset = 0.0 if derivative else np.asarray(params.offset, dtype=float)
    return offset + unit[:, None] * np.asarray(params.amplitude, dtype=float)
