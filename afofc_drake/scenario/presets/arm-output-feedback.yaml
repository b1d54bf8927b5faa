# Any serial arm, output feedback, with a torque a real arm accepts (issue 33; docs: arms, smooth torque). Switch
# the arm with --set 'plant=!UrdfArm {file: PATH}' (or !LibraryRobot {name: ...}); nothing here is sized for one arm.
# - Every per-joint list has one entry, which applies to every joint (gains.Q: position, velocity weights).
# - reference.offset: [] is the arm's own home posture: the least-coupled posture over the reference's range
#   (laws.home: the least of each joint's load comes from the other joints' motion), found by a seeded search.
#   Give a sized list for another home, e.g. --set 'reference.offset=[0, -0.5, 0, 0.8, 0, 1.3, 0]'.
# - The torque scale is a matrix, tau = K u with K = (M(q_d) + D / 50 rad/s) / 2.62 kg m^2, read at every tick at the
#   reference's q_d (joint_scale: per_unit_mass_matrix, posture: reference; 2.62 is the UR5's largest home inertia,
#   D the file's joint damping): the plant's input matrix M^-1 K stays I / 2.62 along the task, every joint
#   direction the same loop gain, coupled ones included. A per-joint scale left M^-1 diag(k)'s eigenvalues up to 2.6
#   times apart on the Panda (its nearly coaxial joints 1 and 3 chattered), and damping_frequency counts the xArm7's
#   and Z1's stiffly damped light wrists as the inertia their motion meets at 50 rad/s. K read once at the square
#   wave's offset (posture: centre, damping at 20 rad/s, issue 33's scale) swung the Panda's wrist by tenths of a
#   radian in the first period and lost it at homes away from its own, under the encoder or behind a few lost
#   commands (docs: the cure, square-wave-beyond). Each joint's fuzzy box widens where its load u = K^-1 tau needs
#   it (load_margin 1.5: the budget covers 1.5 times the load; 1 left the SO-100 unable to hold itself, 2 let the
#   Panda's torque hit its effort limits and chatter), and each joint's budget is capped at its effort limit over
#   K_jj, both read at the offset.
# - An adaptation (Gd 3e6, Q's position weight 100) whose loop stays well below the 1 kHz tick, and the robust
#   term's boundary layer eps0 = 0.006 (0.002 left the Panda's joint 1 at 6 % of its power above 20 Hz, 0.005 the
#   UR3's joint 5 at 5.2 %; the share near 5 % does not fall monotonically with eps0). The previous gains (Gd 1e8, Q 1000, k_j = M_jj / 2.62) tracked every arm within
#   0.01 rad with a torque that switched from one end of its budget to the other at the tick.
# - Measured: docs: arms (the arms table), docs: the cure (square-wave, square-wave-beyond).
# - The discrete form, as hardware runs an arm: the controller and a discrete MultibodyPlant (lagged, joint damping
#   implicit) tick together at 1 kHz, so a file's stiff damping on a light joint costs no tiny steps, and the
#   file's joint limits act.
description: any serial arm, smooth torque, mass-matrix torque scale, per-joint rule base, output feedback, discrete at 1 kHz
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant: !LibraryRobot {name: ur5}
reference: {period: 8.0, amplitude: [0.5], offset: [], wn: 2.0}
controller: !Fuzzy
  gains: {KP: [150.0], KD: [120.0], Q: [100.0, 1.0], phi_g0: 1.0}
  fuzzy: {gamma: 3.0e6, lo: -95.0, hi: 95.0, delta: 5.0, theta0: 0.0, rule_base: per_joint}
  robust: {gamma: 3.0e5, eps0: 0.006, lo: -45.0, hi: 45.0, delta: 5.0, theta_s0: 0.0}
  joint_scale: {source: per_unit_mass_matrix, reference_inertia: 2.62, load_margin: 1.5, damping_frequency: 50.0,
                posture: reference}
observer: {eps: 0.001, H1: [1.0], H2: [1.0]}
actuation: {limit: declared}  # the file's effort limits, where it declares them
disturbance: {kind: none, amplitude: [0.0]}
sampling: {period: 0.001, plant: discrete, discrete_approximation: lagged}
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.005, accuracy: 1.0e-4, use_error_control: true}
