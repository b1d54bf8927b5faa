# spec hash 5b2fe00abf87521c
base: tuned-output-feedback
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
  observer.eps:
    low: 0.001
    high: 0.004
    log: true
    choices: []
    entries: []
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
trials: 40
seed: 0
sampler: tpe
wall_budget_factor: 8.0
min_wall_budget: 20.0
peak_torque_limit: 250.0
