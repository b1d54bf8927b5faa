# The multi-sine on the Franka Panda through its driver, `driver: !Panda {}` (issue 44; docs: On a Franka), with
# arm-output-feedback's settings and panda-output-feedback's adaptation gains (Gd 1e5, the robust term's 3e4), for
# the same reason: the torque's rate, which the adaptation's sets, must stay below the driver's 1000 N m/s. It was
# made from arm-sines-output-feedback before issue 43's cure, of which it carries the scale (read at the reference,
# damping at 50 rad/s, as panda-output-feedback since the cure's seventh round), not the rest (warm start, eps 3 ms,
# eps0 8 ms, the load margin 3).
description: the Franka Panda through its driver (!Panda) on a multi-sine, smooth torque, mass-matrix torque scale, per-joint rule base, output feedback, discrete at 1 kHz
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant: !UrdfArm {file: panda_description/urdf/panda.urdf}
reference: !Sines
  offset: []
  components:
    - {amplitude: [0.12], frequency: 0.25, phase: [1.5707963267948966]}
    - {amplitude: [0.05], frequency: 0.5, phase: [1.5707963267948966]}
    - {amplitude: [0.02], frequency: 1.0, phase: [1.5707963267948966]}
controller: !Fuzzy
  gains: {KP: [150.0], KD: [120.0], Q: [100.0, 1.0], phi_g0: 1.0}
  fuzzy: {gamma: 1.0e5, lo: -95.0, hi: 95.0, delta: 5.0, theta0: 0.0, rule_base: per_joint}
  robust: {gamma: 3.0e4, eps0: 0.006, lo: -45.0, hi: 45.0, delta: 5.0, theta_s0: 0.0}
  joint_scale: {source: per_unit_mass_matrix, reference_inertia: 2.62, load_margin: 1.5, damping_frequency: 50.0,
                posture: reference}
observer: {eps: 0.001, H1: [1.0], H2: [1.0]}
actuation: {limit: declared}  # the file's effort limits, where it declares them
disturbance: {kind: none, amplitude: [0.0]}
sampling: {period: 0.001, plant: discrete, discrete_approximation: lagged}
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.005, accuracy: 1.0e-4, use_error_control: true}
driver: !Panda {}
