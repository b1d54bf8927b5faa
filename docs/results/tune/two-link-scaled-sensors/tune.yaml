# spec hash b7389f611bf7b97c
base: arm-output-feedback
set: ['plant=!TwoLinkArm {l1: 1.0, l2: 1.0, m1: 4.0, m2: 4.0, vertical: false}', 'reference={period:
    8.0, amplitude: [1.0, 1.0], offset: [0.0, 0.0], wn: 2.0}']
space:
  controller.fuzzy.gamma:
    low: 100000.0
    high: 10000000.0
    log: true
    choices: []
    entries: []
  controller.gains.KD:
    low: 30.0
    high: 240.0
    log: false
    choices: []
    entries: [0, 1]
  controller.joint_scale.reference_inertia:
    low: 2.62
    high: 40.0
    log: true
    choices: []
    entries: []
  controller.robust.eps0:
    low: 0.001
    high: 0.03
    log: true
    choices: []
    entries: []
  controller.robust.gamma:
    low: 10000.0
    high: 3000000.0
    log: true
    choices: []
    entries: []
  observer.eps:
    low: 0.003
    high: 0.03
    log: true
    choices: []
    entries: []
trials: 120
seed: 0
sampler: tpe
wall_budget_factor: 8.0
min_wall_budget: 20.0
peak_torque_limit: 250.0
constraints:
  chatter: 0.05
  window: run
conditions:
  delay 1 ms: [encoder.delay_samples=1, encoder.sample_period=0.001]
  encoder 2^17, one tick late: [encoder.counts_per_rev=131072, encoder.delay_samples=1]
  encoder 4096 counts/rev: [encoder.counts_per_rev=4096]
  noise 1e-3 rad: [encoder.noise_std=0.001, encoder.seed=1]
  nominal: []
aggregate: worst
pruner:
  kind: none
  percentile: 50.0
  warmup_trials: 5
  window: 1.0
  mid_run: true
  bound: true
