# The nominal-only tuned preset: the paper's control structure, model-free (phi_g0 = 1), output feedback, continuous.
# Tuned for the nominal case alone, but its observer (eps = 0.00103) amplifies sensor error
# (docs: presets, "Which tuned preset"); tuned-output-feedback is the one tuned for real sensors.
# The boxes come from the torque budget (docs: presets); Gd, Gs, eps, eps0 and Q's position weight are the best
# feasible trial (29, rounded to 3 digits) of `afofc tune specs/tune/two-link-output-feedback.yaml --out F --workers 2`
# (docs/results/tune/two-link-output-feedback/), whose chatter constraint (at most 5 % of each joint's torque power
# above 20 Hz, docs: smooth torque) kept it off the fast gains that switch the torque at the tick.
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
    Q: [30.4, 30.4, 1.0, 1.0]     # paper: I; s = 0.10 e1 + 0.0050 e2 (slope 20 1/s instead of 0.79 1/s)
    phi_g0: 1.0
  fuzzy: {gamma: 1.37e7, lo: -145.0, hi: 145.0, delta: 5.0, theta0: 0.0}      # paper: 3000, [-10, 10], 0.1
  robust: {gamma: 1.44e5, eps0: 0.000812, lo: -95.0, hi: 95.0, delta: 5.0, theta_s0: 0.0}  # paper: 3000, 0.001, [-10, 10], 0.1
observer: {eps: 0.00103, H1: [1.0, 1.0], H2: [1.0, 1.0]}                     # paper: eps = 0.01
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.01, accuracy: 1.0e-4}
