# The generic arm preset (arm-output-feedback) at the chatter study's knee (issue 33; docs/chatter_study.py, docs:
# smooth torque): a torque a real arm accepts, at a cost in tracking on the coupled arms. Everything but the
# controller's adaptation and scale is arm-output-feedback's. Switch the arm with --set 'plant=!UrdfArm {file: PATH}'.
# - k_j = 1 / (M(q_home)^-1)_jj / 2.62 kg m^2 (per unit of the inertia joint j meets when the others move freely;
#   2.62 is the UR5's largest home inertia), and each joint's budget k_j S is capped by the file's effort limit;
#   where a joint's load needs more, its fuzzy box widens (load_margin: the budget covers twice the load).
# - An adaptation (Gd 3e6, Q's position weight 100) whose loop stays well below the 1 kHz tick. arm-output-feedback's
#   Gd 1e8, Q 1000 and k_j = M_jj / 2.62 track every arm of the arms table within 0.01 rad with a torque that
#   switches from one end of its budget to the other at the tick (77 to 100 % of its power above 20 Hz); the Panda's
#   nearly coaxial joints 1 and 3 (1 / (M^-1)_jj 5.7 times below M_jj) chattered even at Gd 1e6 at that scale.
# - Measured (docs: smooth torque, the study's shipped table): the UR3, UR5, UR10 and the three-link example within
#   0.01 rad and at most 5 % of any joint's power above 20 Hz; the Panda, xArm7, Z1 and SO-100 smooth (the Panda's
#   joint 3 excepted) but 0.026 to 0.14 rad off: no setting of the study is both smooth and within 0.01 rad there.
description: any serial arm, smooth torque (the chatter study's knee), per-unit-inverse-inertia gains, per-joint rule base, output feedback, discrete at 1 kHz
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant: !LibraryRobot {name: ur5}
reference: {period: 8.0, amplitude: [0.5], offset: [], wn: 2.0}
controller: !Fuzzy
  gains: {KP: [150.0], KD: [120.0], Q: [100.0, 1.0], phi_g0: 1.0}
  fuzzy: {gamma: 3.0e6, lo: -95.0, hi: 95.0, delta: 5.0, theta0: 0.0, rule_base: per_joint}
  robust: {gamma: 3.0e5, eps0: 0.002, lo: -45.0, hi: 45.0, delta: 5.0, theta_s0: 0.0}
  joint_scale: {source: per_unit_inverse_inertia, reference_inertia: 2.62, load_margin: 2.0}
observer: {eps: 0.001, H1: [1.0], H2: [1.0]}
actuation: {limit: declared}  # the file's effort limits, where it declares them
disturbance: {kind: none, amplitude: [0.0]}
sampling: {period: 0.001, plant: discrete, discrete_approximation: lagged}
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.005, accuracy: 1.0e-4, use_error_control: true}
