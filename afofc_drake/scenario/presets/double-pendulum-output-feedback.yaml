# double_pendulum_simple (example-robot-data 6): a small vertical pendulum (links of 0.2 kg and 0.3 kg,
# 0.1 m apart), gravity on, output feedback, the paper's full 625-rule grid. Home: hanging (q1 = pi).
# Nothing of the plant's dynamics is in the control law except the listed per-joint scale (model
# knowledge, see the README: joint 2 carries more gravity per unit inertia than its M_22 suggests).
# Gains scaled from the UR5 preset by the effective inertia 1 / (M^-1)_11 = 0.0014 kg m^2, and every
# value measured against its neighbours (README, "Arms with gravity").
description: double pendulum with gravity, full rule grid, output feedback
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant: !LibraryRobot {name: double_pendulum_simple}
reference: {period: 8.0, amplitude: [0.5, 0.5], offset: [3.141592653589793, 0.0], wn: 2.0}
controller: !Fuzzy
  gains:
    KP: [150.0, 150.0]
    KD: [120.0, 120.0]
    Q: [30.0, 30.0, 1.0, 1.0]
    phi_g0: 1.0
  fuzzy: {gamma: 9000.0, lo: -0.4, hi: 0.4, delta: 0.02, theta0: 0.0, rule_base: full}
  robust: {gamma: 2700.0, eps0: 0.002, lo: -0.1, hi: 0.1, delta: 0.02, theta_s0: 0.0}
  joint_scale: {source: listed, values: [1.0, 0.6]}
observer: {eps: 0.001, H1: [1.0, 1.0], H2: [1.0, 1.0]}   # 0.0025 chatters in the second period (README)
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.01, accuracy: 1.0e-4}
