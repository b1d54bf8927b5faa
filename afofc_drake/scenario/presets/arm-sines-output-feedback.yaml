# The generic arm preset (arm-output-feedback: its gains, scale, observer, sampling and plant) on a multi-sine
# for any arm: three cosines per joint about the arm's home posture, 0.12 rad at 0.25 Hz, 0.05 rad at 0.5 Hz and
# 0.02 rad at 1 Hz (harmonics: the sum repeats every 4 s, so the steady window t >= 8 s holds two whole periods).
# Each joint reaches +-0.19 rad about home, at most 0.47 rad/s and 1.6 rad/s^2 (docs: tasks). Cosines (phase
# pi/2) start at rest, at home + 0.19 rad. Switch the arm with --set 'plant=!UrdfArm {file: PATH}'.
# - reference.offset: [] is the arm's own home posture for this range (laws.home), as in arm-output-feedback.
# - Measured (docs: smooth torque, the shipped table; docs: tasks): the xArm7 and the UR5 within 0.002 rad, smooth.
#   On the Panda at its searched home for this range the mass-matrix scale does not hold the arm (it falls: 1.95 rad
#   RMS); at the Panda's ready posture, --set 'reference.offset=[0, -0.785, 0, -2.356, 0, 1.571, 0.785]', it tracks
#   to 0.0018 rad with a largest torque rate of 685 N m/s, within the Franka's 1000 N m/s (docs: tasks).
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
  fuzzy: {gamma: 3.0e6, lo: -95.0, hi: 95.0, delta: 5.0, theta0: 0.0, rule_base: per_joint}
  robust: {gamma: 3.0e5, eps0: 0.006, lo: -45.0, hi: 45.0, delta: 5.0, theta_s0: 0.0}
  joint_scale: {source: per_unit_mass_matrix, reference_inertia: 2.62, load_margin: 1.5, damping_frequency: 20.0}
observer: {eps: 0.001, H1: [1.0], H2: [1.0]}
actuation: {limit: declared}  # the file's effort limits, where it declares them
disturbance: {kind: none, amplitude: [0.0]}
sampling: {period: 0.001, plant: discrete, discrete_approximation: lagged}
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.005, accuracy: 1.0e-4, use_error_control: true}
