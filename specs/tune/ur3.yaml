# The generic preset on the UR3, its gains searched.
# afofc tune specs/tune/ur3.yaml --out results/tune-ur3
# Measured at the generic preset's previous gains and scale (set below), before specs/sweep/generic-gains.yaml
# raised them.
base: arm-output-feedback
set: ["plant=!LibraryRobot {name: ur3}",
      "observer.eps=0.0025", "controller.gains.Q=[30.0, 1.0]", "controller.fuzzy.gamma=1.0e6",
      "controller.joint_scale.source=per_unit_inertia", "controller.robust.eps0=0.002",
      "controller.joint_scale.load_margin=2.0",
      "controller.joint_scale.damping_frequency=0.0",
      "controller.joint_scale.posture=centre"]
space:
  controller.fuzzy.gamma: {low: 2.0e5, high: 5.0e6, log: true}
  controller.robust.gamma: {low: 3.0e4, high: 1.0e6, log: true}
  observer.eps: {low: 1.5e-3, high: 5.0e-3, log: true}
  controller.robust.eps0: {low: 5.0e-4, high: 5.0e-3, log: true}
  controller.gains.Q: {low: 10.0, high: 80.0, entries: [0, 1, 2, 3, 4, 5]}  # the position weights of Q
trials: 60
seed: 0
sampler: tpe
# Every joint at most 5 % of its torque power above 20 Hz over the whole run, start included (docs: smooth torque).
constraints: {chatter: 0.05, window: run}
