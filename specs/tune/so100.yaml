# The generic preset on the SO-100 (discrete at 1 kHz), its gains searched, with the preset's joint scale (per
# unit of M_jj, the best on it in the coupled-arm sweeps, docs: arms).
# The observer's eps and eps0 reach lower than in the other arms' specs: the best trials of a narrower space sat
# at their lower ends.
# afofc tune specs/tune/so100.yaml --out results/tune-so100
base: arm-output-feedback
set: ["plant=!UrdfArm {file: so_arm_description/urdf/so100.urdf}"]
space:
  controller.fuzzy.gamma: {low: 1.0e5, high: 5.0e7, log: true}
  controller.robust.gamma: {low: 3.0e4, high: 1.0e6, log: true}
  observer.eps: {low: 1.0e-3, high: 5.0e-3, log: true}
  controller.robust.eps0: {low: 1.5e-4, high: 2.0e-2, log: true}
  controller.gains.Q: {low: 10.0, high: 300.0, entries: [0, 1, 2, 3, 4, 5]}  # the position weights of Q
trials: 60
seed: 0
sampler: tpe
