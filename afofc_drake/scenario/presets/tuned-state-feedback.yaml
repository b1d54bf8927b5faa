# Tuned preset: the paper's control structure, model-free (phi_g0 = 1), state feedback.
# Found by benchmarks/sweep_tuned.py; every change from the paper preset and its reason is
# listed in the README ("The tuned preset").
description: tuned preset (same structure, model-free)
feedback: state
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant: {l1: 1.0, l2: 1.0, m1: 4.0, m2: 4.0, vertical: false}
reference: {period: 8.0, amplitude: [1.0, 1.0], offset: [0.0, 0.0], wn: 2.0}
gains:
  KP: [150.0, 150.0]
  KD: [120.0, 120.0]
  Q: [30.0, 30.0, 1.0, 1.0]     # paper: I; s = 0.1 e1 + 0.005 e2 (slope 20 1/s instead of 0.79 1/s)
  phi_g0: 1.0
fuzzy: {gamma: 3.0e6, lo: -145.0, hi: 145.0, delta: 5.0, theta0: 0.0}      # paper: 3000, [-10, 10], 0.1
robust: {gamma: 3.0e5, eps0: 0.002, lo: -95.0, hi: 95.0, delta: 5.0, theta_s0: 0.0}  # paper: 3000, 0.001, [-10, 10], 0.1
observer: {eps: 0.0025, H1: [1.0, 1.0], H2: [1.0, 1.0]}                     # paper: eps = 0.01
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.01, accuracy: 1.0e-4}
