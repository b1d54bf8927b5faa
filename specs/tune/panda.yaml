# The generic preset on the Franka Panda (discrete at 1 kHz), its gains searched, from where the coupled-arm
# sweeps (docs: arms) found it tracks best: the Panda's usual ready posture and the additive rule base.
# afofc tune specs/tune/panda.yaml --out results/tune-panda
base: arm-output-feedback
set: ["plant=!UrdfArm {file: panda_description/urdf/panda.urdf}",
      "reference.offset=[0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]", controller.fuzzy.rule_base=additive]
space:
  controller.fuzzy.gamma: {low: 1.0e5, high: 5.0e6, log: true}
  controller.robust.gamma: {low: 3.0e4, high: 1.0e6, log: true}
  observer.eps: {low: 1.5e-3, high: 5.0e-3, log: true}
  controller.robust.eps0: {low: 5.0e-4, high: 5.0e-3, log: true}
  controller.gains.Q: {low: 10.0, high: 80.0, entries: [0, 1, 2, 3, 4, 5, 6]}  # the position weights of Q
trials: 40
seed: 0
sampler: tpe
