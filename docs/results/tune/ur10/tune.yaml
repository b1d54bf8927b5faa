# spec hash 275b3dd9d09113f8
base: arm-output-feedback
set: ['plant=!LibraryRobot {name: ur10}', observer.eps=0.0025, 'controller.gains.Q=[30.0,
    1.0]', controller.fuzzy.gamma=1.0e6, controller.joint_scale.source=per_unit_inertia,
  controller.robust.eps0=0.002, controller.joint_scale.load_margin=2.0, controller.joint_scale.damping_frequency=0.0,
  controller.joint_scale.posture=centre]
space:
  controller.fuzzy.gamma:
    low: 200000.0
    high: 5000000.0
    log: true
    choices: []
    entries: []
  controller.gains.Q:
    low: 10.0
    high: 80.0
    log: false
    choices: []
    entries: [0, 1, 2, 3, 4, 5]
  controller.robust.eps0:
    low: 0.0005
    high: 0.005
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
    low: 0.0015
    high: 0.005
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
