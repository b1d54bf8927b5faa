description: 'tuned preset for real sensors (same structure, model-free, 1 kHz) (afofc
  tune: trial 48, 0.2114 rad)'
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
lost_error: 3.0
plant:
  l1: 1.0
  l2: 1.0
  m1: 4.0
  m2: 4.0
  vertical: false
  g: 9.81
controller:
  gains:
    KP: [150.0, 150.0]
    KD: [78.20672043799105, 78.20672043799105]
    Q: [45.37538817249255, 45.37538817249255, 1.0, 1.0]
    phi_g0: 1.0
  fuzzy:
    gamma: 4673259.371516388
    lo: -145.0
    hi: 145.0
    delta: 5.0
    theta0: 0.0
    warm_start: false
    rule_base: full
  robust:
    gamma: 1129755.2952080579
    eps0: 0.0051472464419800145
    lo: -95.0
    hi: 95.0
    delta: 5.0
    theta_s0: 0.0
  joint_scale:
    source: none
    values: []
    reference_inertia: 2.62
    reference_effort: 150.0
    load_margin: 2.0
    damping_frequency: 0.0
    effort_margin: 0.0
    posture: centre
  fused: true
reference:
  period: 8.0
  amplitude: [1.0, 1.0]
  offset: [0.0, 0.0]
  wn: 2.0
observer:
  eps: 0.022501164467521335
  H1: [1.0, 1.0]
  H2: [1.0, 1.0]
  discretisation: tustin
torque_filter:
  time_constant: 0.0
actuation:
  limit: none
  values: []
sampling:
  period: 0.001
  plant: discrete
  discrete_approximation: lagged
disturbance:
  kind: none
  amplitude: [0.0, 0.0]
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
  max_step_size: 0.01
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
