# spec hash f13c3e4b88121800
base: arm-output-feedback
set: ['plant=!UrdfArm {file: panda_description/urdf/panda.urdf}']
space:
  controller.fuzzy.gamma:
    low: 1000000.0
    high: 1000000000.0
    log: true
    choices: []
    entries: []
  controller.gains.Q:
    low: 100.0
    high: 3000.0
    log: false
    choices: []
    entries: [0, 1, 2, 3, 4, 5, 6]
  controller.robust.eps0:
    low: 0.0005
    high: 0.2
    log: true
    choices: []
    entries: []
  controller.robust.gamma:
    low: 30000.0
    high: 1000000.0
    log: true
    choices: []
    entries: []
  observer.eps:
    low: 0.0005
    high: 0.003
    log: true
    choices: []
    entries: []
trials: 60
seed: 0
sampler: tpe
wall_budget_factor: 8.0
min_wall_budget: 20.0
constraints:
  chatter: 0.05
  window: run
aggregate: worst
pruner:
  kind: none
  percentile: 50.0
  warmup_trials: 5
  window: 1.0
  mid_run: true
  bound: true
