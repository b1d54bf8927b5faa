description: any serial arm on a multi-sine, smooth torque, mass-matrix torque scale,
  per-joint rule base, output feedback, discrete at 1 kHz
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
lost_error: 3.0
lost_range_share: 0.5
plant: !LibraryRobot
  name: ur5
controller:
  gains:
    KP: [150.0, 150.0, 150.0, 150.0, 150.0, 150.0]
    KD: [120.0, 120.0, 120.0, 120.0, 120.0, 120.0]
    Q: [100.0, 100.0, 100.0, 100.0, 100.0, 100.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    phi_g0: 1.0
  fuzzy:
    gamma: 300000.0
    lo: -95.0
    hi: 95.0
    delta: 5.0
    theta0: 0.0
    warm_start: true
    rate_follows_budget: 0.0
    rule_base: per_joint
  robust:
    gamma: 300000.0
    eps0: 0.008
    lo: -45.0
    hi: 45.0
    delta: 5.0
    theta_s0: 45.0
  joint_scale:
    source: per_unit_mass_matrix
    values: []
    reference_inertia: 2.62
    reference_effort: 150.0
    load_margin: 3.0
    damping_frequency: 50.0
    effort_margin: 0.0
    posture: reference
    rated_payload: 0.0
    rated_payload_body: ''
  fused: true
reference: !Sines
  offset: [1.393, 1.495, -1.571, 1.571, 1.571, 1.571]
  components:
  - amplitude: [0.12, 0.12, 0.12, 0.12, 0.12, 0.12]
    frequency: 0.25
    phase: [1.5707963267948966, 1.5707963267948966, 1.5707963267948966, 1.5707963267948966,
      1.5707963267948966, 1.5707963267948966]
  - amplitude: [0.05, 0.05, 0.05, 0.05, 0.05, 0.05]
    frequency: 0.5
    phase: [1.5707963267948966, 1.5707963267948966, 1.5707963267948966, 1.5707963267948966,
      1.5707963267948966, 1.5707963267948966]
  - amplitude: [0.02, 0.02, 0.02, 0.02, 0.02, 0.02]
    frequency: 1.0
    phase: [1.5707963267948966, 1.5707963267948966, 1.5707963267948966, 1.5707963267948966,
      1.5707963267948966, 1.5707963267948966]
observer:
  eps: 0.003
  H1: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
  H2: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
  discretisation: zoh
torque_filter:
  time_constant: 0.0
actuation:
  limit: declared
  values: []
sampling:
  period: 0.001
  plant: discrete
  discrete_approximation: lagged
disturbance:
  kind: none
  amplitude: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  frequency: 1.0
  phase: 0.0
encoder:
  counts_per_rev: 0
  noise_std: 0.0
  seed: 0
  sample_period: 0.001
  delay_samples: 0
friction:
  viscous: []
  coulomb: []
  velocity_scale: 0.01
payload:
  mass: 0.0
  at_time: 4.0
  offset: [0.0, 0.0, 0.0]
  body: ''
smoothness:
  cutoff: 20.0
  warn_share: 0.05
  rate_limit: []
  rate_share: 0.99
simulator:
  integration_scheme: runge_kutta3
  max_step_size: 0.005
  accuracy: 0.0001
  use_error_control: true
  start_time: 0.0
  target_realtime_rate: 0.0
  publish_every_time_step: false
driver:
  watchdog_age: 0.01
  brake_time: 1.0
  brake_damping: 10.0
  gravity_compensation: false
  status_channel: IIWA_STATUS
  command_channel: IIWA_COMMAND
