# The generic arm preset (arm-output-feedback: its scale, observer, sampling, plant and gains but Gd) on a multi-sine
# for any arm: three cosines per joint about the arm's home posture, 0.12 rad at 0.25 Hz, 0.05 rad at 0.5 Hz and
# 0.02 rad at 1 Hz (harmonics: the sum repeats every 4 s, so the steady window t >= 8 s holds two whole periods).
# Each joint reaches +-0.19 rad about home, at most 0.47 rad/s and 1.6 rad/s^2 (docs: tasks). Cosines (phase
# pi/2) start at rest, at home + 0.19 rad. Switch the arm with --set 'plant=!UrdfArm {file: PATH}'.
# - reference.offset: [] is the arm's own home posture for this range (laws.home), as in arm-output-feedback.
#   The torque scale K reads the arm's inertia at the task's centre, the offset (the sines start at its edge,
#   offset + 0.19 rad; read there, the Panda's joint 2 budget effort / K_22 was 1.03 times the load its path needs,
#   and it fell: 1.95 rad steady RMS; docs: smooth torque, a smooth task).
# - The adaptation Gd 1e6, not the square wave's 3e6: on this gentle task the faster one left the Panda's torque rate
#   at 2.2e3 N m/s (bursts at the top of the range while Theta sits at its box's edges), above the Franka's
#   1000 N m/s; at 1e6 every arm below it, within 0.002 rad (docs: smooth torque, the shipped table; docs: tasks).
description: any serial arm on a multi-sine, smooth torque, mass-matrix torque scale, per-joint rule base, output feedback, discrete at 1 kHz
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant: !LibraryRobot {name: ur5}
reference: !Sines
  offset: []
  components:
    - {amplitude: [0.12], frequency: 0.25, phase: [1.5707963267948966]}
    - {amplitude: [0.05], frequency: 0.5, phase: [1.5707963267948966]}
    - {amplitude: [0.02], frequency: 1.0, phase: [1.5707963267948966]}
controller: !Fuzzy
  gains: {KP: [150.0], KD: [120.0], Q: [100.0, 1.0], phi_g0: 1.0}
  fuzzy: {gamma: 1.0e6, lo: -95.0, hi: 95.0, delta: 5.0, theta0: 0.0, rule_base: per_joint}
  robust: {gamma: 3.0e5, eps0: 0.006, lo: -45.0, hi: 45.0, delta: 5.0, theta_s0: 0.0}
  joint_scale: {source: per_unit_mass_matrix, reference_inertia: 2.62, load_margin: 1.5, damping_frequency: 20.0}
observer: {eps: 0.001, H1: [1.0], H2: [1.0]}
actuation: {limit: declared}  # the file's effort limits, where it declares them
disturbance: {kind: none, amplitude: [0.0]}
sampling: {period: 0.001, plant: discrete, discrete_approximation: lagged}
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.005, accuracy: 1.0e-4, use_error_control: true}
