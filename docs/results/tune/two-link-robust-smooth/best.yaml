description: 'tuned for the nominal case alone (same structure, model-free, continuous)
  (afofc tune: trial 14, 0.1784 rad)'
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
lost_error: 3.0
lost_range_share: 0.5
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
    KD: [120.0, 120.0]
    Q: [42.90520819252531, 42.90520819252531, 1.0, 1.0]
    phi_g0: 1.0
  fuzzy:
    gamma: 31936677.20960894
    lo: -145.0
    hi: 145.0
    delta: 5.0
    theta0: 0.0
    warm_start: false
    rate_follows_budget: 0.0
    rule_base: full
  robust:
    gamma: 107309.43875196204
    eps0: 0.01603435664808594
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
    rated_payload: 0.0
    rated_payload_body: ''
  fused: true
reference:
  period: 8.0
  amplitude: [1.0, 1.0]
  offset: [0.0, 0.0]
  wn: 2.0
observer:
  eps: 0.021201152841707142
  H1: [1.0, 1.0]
  H2: [1.0, 1.0]
  discretisation: zoh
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
