# The generic preset on the Franka Panda (discrete at 1 kHz), as shipped (the mass-matrix scale read at the
# reference, eps 0.001, Q 100, Gd 3e6, eps0 0.006: trial 0), its gains searched under the chatter constraint over the
# whole run (docs/results/tune/panda/).
# afofc tune specs/tune/panda.yaml --out results/tune-panda
base: arm-output-feedback
set: ["plant=!UrdfArm {file: panda_description/urdf/panda.urdf}"]
space:
  controller.fuzzy.gamma: {low: 1.0e6, high: 1.0e9, log: true}
  controller.robust.gamma: {low: 3.0e4, high: 1.0e6, log: true}
  observer.eps: {low: 5.0e-4, high: 3.0e-3, log: true}
  controller.robust.eps0: {low: 5.0e-4, high: 2.0e-1, log: true}
  controller.gains.Q: {low: 100.0, high: 3000.0, entries: [0, 1, 2, 3, 4, 5, 6]}  # the position weights of Q
trials: 60
seed: 0
sampler: tpe
# Every joint at most 5 % of its torque power above 20 Hz over the whole run, start included (docs: smooth torque).
constraints: {chatter: 0.05, window: run}
