# Tuned preset: the paper's control structure, model-free (phi_g0 = 1), state feedback, tuned for real sensors.
# The controller and a discrete plant tick together at 1 kHz, as hardware runs an arm. Gd, Gs, eps, eps0 and Q's
# position weight were found by `afofc tune specs/tune/two-link-robust.yaml` (its best trial, rounded to 3 digits),
# for the worst of the nominal case, a 4096-count encoder, 1e-3 rad noise and a 1 ms delay. The boxes come from
# the torque budget (docs: presets). tuned-nominal-output-feedback is the one tuned for the nominal case alone.
description: tuned preset for real sensors (same structure, model-free, 1 kHz)
feedback: state
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant: {l1: 1.0, l2: 1.0, m1: 4.0, m2: 4.0, vertical: false}
reference: {period: 8.0, amplitude: [1.0, 1.0], offset: [0.0, 0.0], wn: 2.0}
controller: !Fuzzy
  gains:
    KP: [150.0, 150.0]
    KD: [120.0, 120.0]
    Q: [117.0, 117.0, 1.0, 1.0]   # paper: I
    phi_g0: 1.0
  fuzzy: {gamma: 4.93e7, lo: -145.0, hi: 145.0, delta: 5.0, theta0: 0.0}      # paper: 3000, [-10, 10], 0.1
  robust: {gamma: 8.87e5, eps0: 0.00133, lo: -95.0, hi: 95.0, delta: 5.0, theta_s0: 0.0}  # paper: 3000, 0.001, [-10, 10], 0.1
observer: {eps: 0.00199, H1: [1.0, 1.0], H2: [1.0, 1.0]}                     # paper: eps = 0.01
sampling: {period: 0.001, plant: discrete, discrete_approximation: lagged}
