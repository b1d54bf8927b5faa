# spec hash eb539c273689e02c
base: tuned-output-feedback
set: [observer.discretisation=tustin]
space:
  controller.fuzzy.gamma:
    low: 100000.0
    high: 30000000.0
    log: true
    choices: []
    entries: []
  controller.gains.KD:
    low: 30.0
    high: 240.0
    log: false
    choices: []
    entries: [0, 1]
  controller.gains.Q:
    low: 10.0
    high: 120.0
    log: false
    choices: []
    entries: [0, 1]
  controller.robust.eps0:
    low: 0.0003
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
    low: 0.002
    high: 0.03
    log: true
    choices: []
    entries: []
trials: 60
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
