# The generic preset on the Franka Panda (discrete at 1 kHz), its gains searched.
# afofc tune specs/tune/panda.yaml --out results/tune-panda
base: arm-output-feedback
set: ["plant=!UrdfArm {file: panda_description/urdf/panda.urdf}"]
space:
  controller.fuzzy.gamma: {low: 1.0e5, high: 5.0e6, log: true}
  controller.robust.gamma: {low: 3.0e4, high: 1.0e6, log: true}
  observer.eps: {low: 1.5e-3, high: 5.0e-3, log: true}
  controller.robust.eps0: {low: 5.0e-4, high: 5.0e-3, log: true}
  controller.gains.Q: {low: 10.0, high: 80.0, entries: [0, 1, 2, 3, 4, 5, 6]}  # the position weights of Q
trials: 40
seed: 0
sampler: tpe
