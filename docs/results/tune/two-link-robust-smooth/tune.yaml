# spec hash 689eac81b5a1f52d
base: tuned-nominal-output-feedback
set: [sampling.period=0.001, sampling.plant=discrete]
space:
  controller.fuzzy.gamma:
    low: 1000000.0
    high: 50000000.0
    log: true
    choices: []
    entries: []
  controller.gains.Q:
    low: 10.0
    high: 120.0
    log: false
    choices: []
    entries: [0, 1]
  controller.robust.eps0:
    low: 0.0003
    high: 0.02
    log: true
    choices: []
    entries: []
  controller.robust.gamma:
    low: 100000.0
    high: 3000000.0
    log: true
    choices: []
    entries: []
  observer.eps:
    low: 0.001
    high: 0.03
    log: true
    choices: []
    entries: []
trials: 50
seed: 0
sampler: tpe
wall_budget_factor: 8.0
min_wall_budget: 20.0
peak_torque_limit: 250.0
constraints:
  chatter: 0.05
  window: steady
conditions:
  delay 1 ms: [encoder.delay_samples=1, encoder.sample_period=0.001]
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
