# The generic arm preset (arm-output-feedback: its sampling, plant, gains and scale; not its Gd nor observer eps)
# on a multi-sine for any arm: three cosines per joint about the arm's home posture, 0.12 rad at 0.25 Hz,
# 0.05 rad at 0.5 Hz and 0.02 rad at 1 Hz (harmonics: the sum repeats every 4 s, so the steady window t >= 8 s holds
# two whole periods). Each joint reaches +-0.19 rad about home, at most 0.47 rad/s and 1.6 rad/s^2 (docs: tasks).
# Cosines (phase pi/2) start at rest, at home + 0.19 rad. Switch the arm with --set 'plant=!UrdfArm {file: PATH}'.
# - reference.offset: [] is the arm's own home posture for this range (laws.home), as in arm-output-feedback.
#   The fuzzy boxes, budgets and caps read the arm's inertia at the task's centre, the offset (the sines start at its
#   edge, offset + 0.19 rad; read there, the Panda's joint 2 budget effort / K_22 was 1.03 times the load its path
#   needs, and it fell: 1.95 rad steady RMS; docs: smooth torque, a smooth task); the scale K itself is read at q_d
#   (below).
# - The preset for smooth tasks that start at rest, at postures and on tasks no one tuned for, with an encoder read
#   one tick late (issue 43; docs: the cure, its table from docs/results/cure/*.json, made by research/cure/measure.py
#   over a seeded set of homes in the middle half of each joint range on four arms, sines and minimum-jerk moves,
#   judged over the whole run, start included, at the tick; the row w100-gamma3e5-eps3 is this preset's values):
#   the fuzzy adaptation Gd 3e5 (3e6, the square wave's, and 1e6, this preset's before, raised the torque that holds
#   the arm against gravity and follows the task above each joint's rate limit), the joint damping counted as
#   inertia at 100 rad/s in the scale (damping_frequency; at 20 the xArm7's and Z1's stiffly damped wrists
#   limit-cycled at the tick under one tick of encoder delay) and the observer's eps 3 ms, three ticks (at 1 ms, the
#   tick, its velocity is a finite difference of the encoder's counts). arm-output-feedback keeps issue 33's
#   adaptation and observer: its square wave asks for the fast adaptation, and with these the Panda lost it (docs: the
#   cure, the front); it shares this preset's scale (read at q_d, the damping at 50 rad/s) since the seventh round.
# - Measured again on the generalisation bench (issue 43; docs: the cure, the second round): its neighbours there, the
#   loop gain (joint_scale.reference_inertia), the fuzzy box (fuzzy.lo/hi) and the observer's eps, each trade the
#   encoder's chatter or the runs lost against the payload and the tracking, and none succeeds on more runs with
#   fewer lost (docs/results/cure/bench-front.md, from docs/results/cure/bench-*/summary.csv): these values stay.
# - The torque scale K = M / M_ref read at the reference's q_d at every tick (joint_scale.posture: reference,
#   diagrams.posture_scale), not once at the task's centre: on the Panda's homes where joints 1 and 3 are nearly
#   coaxial (q2 near 0) M moves fast, M(q)^-1 K read at the centre left I / M_ref as q2 moved and the arm was lost
#   (docs: the cure, the scale that follows the reference; docs/results/cure/posture-scale.md).
# - Theta(0) from the model (fuzzy.warm_start: true): the first torque holds the arm at home, where it starts at
#   rest, instead of rising from zero as the arm sags (the start's torque rate and the budget of a light arm), and
#   the robust term's boundary layer eps0 8 ms (6 ms before: with the warm start, the late encoder's counts chattered
#   through it on the UR5's and the UR10's light wrists). Measured on the bench, with their neighbours (docs: the
#   cure, the fourth round; docs/results/cure/bench-front.md).
# - The budget covers 3 times the load the URDF gives along the task (joint_scale.load_margin, 1.5 before): a joint's
#   fuzzy box is then wide enough to take a payload no controller is told of (docs: the cure, the fourth round).
# - The joint damping counted as inertia at 50 rad/s (100 in the first round, which 20 limit-cycled): with the rest
#   of the fourth round, the xArm7's and the Z1's damped wrists hold their payload rows there (docs: the cure).
# - theta_s(0) at its box's top (robust.theta_s0: 45, 0 before): in every bench run theta_s climbed there within its
#   first second, and that climb was the start's torque rate (a xArm7 run failed on it alone). Started there, the
#   bench's median torque rate falls on most rows and the xArm7's encoder and payload rows reach 90 % (docs: the
#   cure, the ninth round; docs/results/cure/bench-front.md).
# - lost_error 0.5 rad (3 by default, which the paper's square wave needs): a smooth task swings each joint at most
#   0.19 rad about home here, and the bench's 0.25 rad a move; a joint 0.5 rad off it has lost the arm (on the bench
#   under 3 rad, the UR10's wrist that let its payload fall hung 0.5 to 1.4 rad off its task and printed ok).
description: any serial arm on a multi-sine, smooth torque, mass-matrix torque scale, per-joint rule base, output feedback, discrete at 1 kHz
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
lost_error: 0.5
plant: !LibraryRobot {name: ur5}
reference: !Sines
  offset: []
  components:
    - {amplitude: [0.12], frequency: 0.25, phase: [1.5707963267948966]}
    - {amplitude: [0.05], frequency: 0.5, phase: [1.5707963267948966]}
    - {amplitude: [0.02], frequency: 1.0, phase: [1.5707963267948966]}
controller: !Fuzzy
  gains: {KP: [150.0], KD: [120.0], Q: [100.0, 1.0], phi_g0: 1.0}
  fuzzy: {gamma: 3.0e5, lo: -95.0, hi: 95.0, delta: 5.0, theta0: 0.0, rule_base: per_joint, warm_start: true}
  robust: {gamma: 3.0e5, eps0: 0.008, lo: -45.0, hi: 45.0, delta: 5.0, theta_s0: 45.0}
  joint_scale: {source: per_unit_mass_matrix, reference_inertia: 2.62, load_margin: 3.0, damping_frequency: 50.0,
                posture: reference}
observer: {eps: 0.003, H1: [1.0], H2: [1.0], discretisation: zoh}
actuation: {limit: declared}  # the file's effort limits, where it declares them
disturbance: {kind: none, amplitude: [0.0]}
sampling: {period: 0.001, plant: discrete, discrete_approximation: lagged}
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.005, accuracy: 1.0e-4, use_error_control: true}
