# The nominal-only tuned preset: the paper's control structure, model-free (phi_g0 = 1), output feedback, continuous.
# Tuned for the nominal case alone, but its observer (eps = 0.00119) amplifies sensor error
# (docs: presets, "Which tuned preset"); tuned-output-feedback is the one tuned for real sensors.
# The boxes come from the torque budget (docs: presets); Gs, eps and eps0 were found by
# `afofc tune specs/tune/two-link-output-feedback.yaml` (its best trial, rounded to 3 digits). Gd and Q's position
# weight are the chatter study's (docs/chatter_study.py, docs: smooth torque), as in tuned-output-feedback: the
# tune's Gd 1.93e7 and Q 58.7 were of the fast kind whose torque switches at the tick.
description: tuned for the nominal case alone (same structure, model-free, continuous)
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant: {l1: 1.0, l2: 1.0, m1: 4.0, m2: 4.0, vertical: false}
reference: {period: 8.0, amplitude: [1.0, 1.0], offset: [0.0, 0.0], wn: 2.0}
controller: !Fuzzy
  gains:
    KP: [150.0, 150.0]
    KD: [120.0, 120.0]
    Q: [30.0, 30.0, 1.0, 1.0]     # paper: I; s = 0.10 e1 + 0.0050 e2 (slope 20 1/s instead of 0.79 1/s)
    phi_g0: 1.0
  fuzzy: {gamma: 1.0e7, lo: -145.0, hi: 145.0, delta: 5.0, theta0: 0.0}      # paper: 3000, [-10, 10], 0.1
  robust: {gamma: 3.69e5, eps0: 0.000963, lo: -95.0, hi: 95.0, delta: 5.0, theta_s0: 0.0}  # paper: 3000, 0.001, [-10, 10], 0.1
observer: {eps: 0.00119, H1: [1.0, 1.0], H2: [1.0, 1.0]}                     # paper: eps = 0.01
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.01, accuracy: 1.0e-4}
