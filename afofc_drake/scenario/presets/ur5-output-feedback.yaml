# UR5 (example-robot-data 6), gravity on, 6 joints, output feedback: the fuzzy controller learns
# gravity and the coupled dynamics; nothing of the plant's dynamics is in the control law except
# the per-joint scale k_j = M_jj(q_home) / 2.62 kg m^2 (the UR5's largest, so k_j = M_jj / max_i M_ii) and each
# joint's budget, both model knowledge from the URDF: the budget covers twice the joint's load along the
# reference plus 10 % of its effort limit (unmodelled disturbance), capped by that limit.
description: UR5 with gravity, per-joint rule base, output feedback
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant: !LibraryRobot {name: ur5}
reference:
  period: 8.0
  amplitude: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
  offset: [0.0, -1.57, 1.57, -1.57, -1.57, 0.0]
  wn: 2.0
controller: !Fuzzy
  gains:
    KP: [150.0, 150.0, 150.0, 150.0, 150.0, 150.0]
    KD: [120.0, 120.0, 120.0, 120.0, 120.0, 120.0]
    Q: [30.0, 30.0, 30.0, 30.0, 30.0, 30.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    phi_g0: 1.0
  fuzzy: {gamma: 1.0e6, lo: -95.0, hi: 95.0, delta: 5.0, theta0: 0.0, rule_base: per_joint}
  robust: {gamma: 3.0e5, eps0: 0.002, lo: -45.0, hi: 45.0, delta: 5.0, theta_s0: 0.0}
  joint_scale: {source: per_unit_inertia, reference_inertia: 2.62, load_margin: 2.0, effort_margin: 0.1}
observer: {eps: 0.0025, H1: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0], H2: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]}
actuation: {limit: urdf}
disturbance: {kind: none, amplitude: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}
# Fixed 5 ms RK3 steps: the step is limited by stability (observer poles at 1/eps = 400 rad/s), not by
# accuracy; error control bounces on that edge and wastes 13 % of the evaluations in rejected steps.
# tests/integration/test_arms.py checks this run against an error-controlled one at accuracy 1e-6.
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.005, use_error_control: false}
