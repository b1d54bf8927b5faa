# The generic preset on the xArm7 (discrete at 1 kHz), its gains searched, with the joint scale the coupled-arm
# sweeps (docs: arms) found best on it: per unit of effort.
# afofc tune specs/tune/xarm7.yaml --out results/tune-xarm7
base: arm-output-feedback
set: ["plant=!UrdfArm {file: xarm_description/urdf/xarm7.urdf}", controller.joint_scale.source=per_unit_effort]
# Wider than the Panda's: on the effort scale the best of a 40-trial search sat at the upper ends of Gd, eps0 and Q.
space:
  controller.fuzzy.gamma: {low: 1.0e5, high: 5.0e7, log: true}
  controller.robust.gamma: {low: 3.0e4, high: 1.0e6, log: true}
  observer.eps: {low: 1.5e-3, high: 5.0e-3, log: true}
  controller.robust.eps0: {low: 5.0e-4, high: 2.0e-2, log: true}
  controller.gains.Q: {low: 10.0, high: 300.0, entries: [0, 1, 2, 3, 4, 5, 6]}  # the position weights of Q
trials: 60
seed: 0
sampler: tpe
