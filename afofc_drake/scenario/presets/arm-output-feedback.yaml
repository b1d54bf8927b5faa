# Any serial arm, output feedback, with a torque a real arm accepts (issue 33; docs: arms, smooth torque). Switch
# the arm with --set 'plant=!UrdfArm {file: PATH}' (or !LibraryRobot {name: ...}); nothing here is sized for one arm.
# - Every per-joint list has one entry, which applies to every joint (gains.Q: position, velocity weights).
# - reference.offset: [] is the arm's own home posture: the least-coupled posture over the reference's range
#   (laws.home: the least of each joint's load comes from the other joints' motion), found by a seeded search.
#   Give a sized list for another home, e.g. --set 'reference.offset=[0, -0.5, 0, 0.8, 0, 1.3, 0]'.
# - The torque scale is a matrix, tau = K u with K = (M(q_home) + D / 100 rad/s) / 2.62 kg m^2 (joint_scale:
#   per_unit_mass_matrix; 2.62 is the UR5's largest home inertia, D the file's joint damping; q_home the task's
#   centre, here the square wave's offset, where it starts): the plant's input
#   matrix M^-1 K is I / 2.62 near home, every joint direction the same loop gain, coupled ones included. A
#   per-joint scale left M^-1 diag(k)'s eigenvalues up to 2.6 times apart on the Panda (its nearly coaxial joints 1
#   and 3 chattered), and damping_frequency counts the xArm7's and Z1's stiffly damped light wrists as the inertia
#   their motion meets at 100 rad/s (below). Each joint's fuzzy box widens where its load u = K^-1 tau needs it
#   (load_margin 1.5: the budget covers 1.5 times the load; 1 left the SO-100 unable to hold itself, 2 let the
#   Panda's torque hit its effort limits and chatter), and each joint's budget is capped at its effort limit over K_jj.
# - The adaptation and the observer for postures and smooth tasks no one tuned for (issue 43; docs: the cure, its
#   candidates' table from docs/results/cure/*.json, made by studies_cure/measure.py over a seeded set of homes in
#   the middle half of each joint range on four arms, judged over the whole run, start included, at the tick):
#   the fuzzy adaptation Gd 3e5 (Gd 3e6, as issue 33 shipped, raised the torque that holds the arm against gravity
#   and follows the task at several times each joint's rate limit), the joint damping counted as inertia at
#   100 rad/s in the scale (damping_frequency; at 20 the xArm7's and Z1's stiffly damped wrists limit-cycled at the
#   tick under one tick of encoder delay), and the observer's eps 3 ms, three ticks (at 1 ms its velocity is a
#   finite difference of the encoder's counts). Q's position weight 100 and the robust term's boundary layer
#   eps0 = 0.006 are issue 33's. The square wave below asks for the faster adaptation: on some arms its steady
#   RMS passes 0.01 rad at Gd 3e5 (docs: arms, the arms table; the front: docs: the cure); for a square wave task
#   set controller.fuzzy.gamma=3.0e6 (and damping_frequency=20.0, observer.eps=0.001 for issue 33's preset).
# - Measured: docs: arms, the arms table (the square wave on every arm it lists, from docs/results/generic/), and
#   docs: the cure (the seeded set, ideal, encoder 2^17 one tick late, payload). Issue 33's preset and its front
#   are in docs: smooth torque.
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
  fuzzy: {gamma: 3.0e5, lo: -95.0, hi: 95.0, delta: 5.0, theta0: 0.0, rule_base: per_joint}
  robust: {gamma: 3.0e5, eps0: 0.006, lo: -45.0, hi: 45.0, delta: 5.0, theta_s0: 0.0}
  joint_scale: {source: per_unit_mass_matrix, reference_inertia: 2.62, load_margin: 1.5, damping_frequency: 100.0}
observer: {eps: 0.003, H1: [1.0], H2: [1.0], discretisation: zoh}
actuation: {limit: declared}  # the file's effort limits, where it declares them
disturbance: {kind: none, amplitude: [0.0]}
sampling: {period: 0.001, plant: discrete, discrete_approximation: lagged}
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.005, accuracy: 1.0e-4, use_error_control: true}
