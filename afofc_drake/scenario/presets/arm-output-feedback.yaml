# Any serial arm, output feedback: gains per unit of joint inertia, chosen by a sweep over seven arms (the Panda,
# xArm7, Z1, SO-100, UR3, UR5, UR10 and the three-link example: specs/sweep/generic-gains.yaml, docs: arms).
# Switch the arm with --set 'plant=!UrdfArm {file: PATH}' (or !LibraryRobot {name: ...}); nothing here is sized
# for one arm.
# - Every per-joint list has one entry, which applies to every joint (gains.Q: position, velocity weights).
# - reference.offset: [] is the arm's own home posture: the least-coupled posture over the reference's range
#   (laws.home: the least of each joint's load comes from the other joints' motion), found by a seeded search.
#   Give a sized list for another home, e.g. --set 'reference.offset=[0, -0.5, 0, 0.8, 0, 1.3, 0]'.
# - k_j = M_jj(q_home) / 2.62 kg m^2 (the UR5's largest home inertia), and each joint's budget k_j S is capped by
#   the file's effort limit; where a joint's load (gravity, damping, the reference's acceleration) needs more, its
#   fuzzy box widens (load_margin: the budget covers twice the load).
# - A fast observer (eps = the tick) and fast adaptation (Q, Gd): the distal joints of coupled arms, light and
#   loaded by the proximal joints' motion, track only with them (docs: arms).
# - The discrete form, as hardware runs an arm: the controller and a discrete MultibodyPlant (lagged, joint damping
#   implicit) tick together at 1 kHz, so a file's stiff damping on a light joint costs no tiny steps, and the
#   file's joint limits act.
description: any serial arm, per-unit-inertia gains, per-joint rule base, output feedback, discrete at 1 kHz
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant: !LibraryRobot {name: ur5}
reference: {period: 8.0, amplitude: [0.5], offset: [], wn: 2.0}
controller: !Fuzzy
  gains: {KP: [150.0], KD: [120.0], Q: [1000.0, 1.0], phi_g0: 1.0}
  fuzzy: {gamma: 1.0e8, lo: -95.0, hi: 95.0, delta: 5.0, theta0: 0.0, rule_base: per_joint}
  robust: {gamma: 3.0e5, eps0: 0.002, lo: -45.0, hi: 45.0, delta: 5.0, theta_s0: 0.0}
  joint_scale: {source: per_unit_inertia, reference_inertia: 2.62, load_margin: 2.0}
observer: {eps: 0.001, H1: [1.0], H2: [1.0]}
actuation: {limit: declared}  # the file's effort limits, where it declares them
disturbance: {kind: none, amplitude: [0.0]}
sampling: {period: 0.001, plant: discrete, discrete_approximation: lagged}
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.005, accuracy: 1.0e-4, use_error_control: true}
