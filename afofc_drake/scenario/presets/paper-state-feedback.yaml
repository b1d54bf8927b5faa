# The paper's Section V parameters (see ../shared/design/controller-math.md), state feedback.
# Values not given by the paper: eps0 = 0.001 (chosen: s = B^T P e is about 0.0033 e1 + 0.0042 e2
# here, so tanh(s/eps0) saturates for |e1| above ~0.3 rad and stays linear below), and
# Theta(0) = theta_s(0) = e_hat(0) = 0.
description: paper preset (Section V parameters)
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
    Q: [1.0, 1.0, 1.0, 1.0]
    phi_g0: 1.0
  fuzzy: {gamma: 3000.0, lo: -10.0, hi: 10.0, delta: 0.1, theta0: 0.0}
  robust: {gamma: 3000.0, eps0: 0.001, lo: -10.0, hi: 10.0, delta: 0.1, theta_s0: 0.0}
observer: {eps: 0.01, H1: [1.0, 1.0], H2: [1.0, 1.0]}
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.01, accuracy: 1.0e-4}
