# spec hash 3fba655a6616511f
base: tuned-nominal-output-feedback
set: []
space:
  controller.fuzzy.gamma:
    low: 1000000.0
    high: 20000000.0
    log: true
    choices: []
    entries: []
  controller.gains.Q:
    low: 10.0
    high: 80.0
    log: false
    choices: []
    entries: [0, 1]
  controller.robust.eps0:
    low: 0.0005
    high: 0.005
    log: true
    choices: []
    entries: []
  controller.robust.gamma:
    low: 100000.0
    high: 2000000.0
    log: true
    choices: []
    entries: []
  observer.eps:
    low: 0.001
    high: 0.004
    log: true
    choices: []
    entries: []
trials: 40
seed: 0
sampler: tpe
wall_budget_factor: 8.0
min_wall_budget: 20.0
peak_torque_limit: 250.0
constraints:
  chatter: 0.05
aggregate: worst
pruner:
  kind: none
  percentile: 50.0
  warmup_trials: 5
  window: 1.0
  mid_run: true
  bound: true
