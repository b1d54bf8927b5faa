description: tuned preset for real sensors (same structure, model-free, 1 kHz)
feedback: state
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant:
  l1: 1.0
  l2: 1.0
  m1: 4.0
  m2: 4.0
  vertical: false
  g: 9.81
controller: !SlotineLi
  Lambda: [10.0, 10.0]
  K: [400.0, 400.0]
  gamma: [50.0, 50.0]
  model_mass_scale: 1.3
reference:
  period: 8.0
  amplitude: [1.0, 1.0]
  offset: [0.0, 0.0]
  wn: 2.0
observer:
  eps: 0.00199
  H1: [1.0, 1.0]
  H2: [1.0, 1.0]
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
smoothness:
  cutoff: 20.0
  warn_share: 0.05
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
  gravity_compensation: true
  status_channel: IIWA_STATUS
  command_channel: IIWA_COMMAND
