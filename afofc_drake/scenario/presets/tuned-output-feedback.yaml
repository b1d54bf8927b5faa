# Tuned preset: the paper's control structure, model-free (phi_g0 = 1), output feedback, tuned for real sensors.
# The controller and a discrete plant tick together at 1 kHz, as hardware runs an arm. Gs, eps and eps0 were found
# by `afofc tune specs/tune/two-link-robust.yaml` (its best trial, rounded to 3 digits), for the worst of the
# nominal case, a 4096-count encoder, 1e-3 rad noise and a 1 ms delay. Gd and Q's position weight are the chatter
# study's (research/chatter_study.py, docs: smooth torque): the tune's Gd 4.93e7 and Q 117 won their tracking with a
# torque that switched at the tick (87 to 98 % of its power above 20 Hz); Gd 1e7 and Q 30 put the adaptation's
# loop well below the tick, smooth in the nominal case and within 0.01 rad under the three sensor errors (which
# still chatter: the encoder's steps and the noise pass through the observer's velocity into the robust term's
# tanh). The boxes come from the torque budget (docs: presets). tuned-nominal-output-feedback is the one tuned for
# the nominal case alone.
description: tuned preset for real sensors (same structure, model-free, 1 kHz)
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
    Q: [30.0, 30.0, 1.0, 1.0]     # paper: I
    phi_g0: 1.0
  fuzzy: {gamma: 1.0e7, lo: -145.0, hi: 145.0, delta: 5.0, theta0: 0.0}      # paper: 3000, [-10, 10], 0.1
  robust: {gamma: 8.87e5, eps0: 0.00133, lo: -95.0, hi: 95.0, delta: 5.0, theta_s0: 0.0}  # paper: 3000, 0.001, [-10, 10], 0.1
observer: {eps: 0.00199, H1: [1.0, 1.0], H2: [1.0, 1.0]}                     # paper: eps = 0.01
sampling: {period: 0.001, plant: discrete, discrete_approximation: lagged}
