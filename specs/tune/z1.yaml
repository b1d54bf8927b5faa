# The generic preset on the Unitree Z1 (discrete at 1 kHz), its gains searched, with the joint scale the
# coupled-arm sweeps (docs: arms) found best on it: per unit of effort.
# The observer's eps reaches lower and eps0 higher than in the other arms' specs: the best trials of a narrower
# space sat at those ends.
# afofc tune specs/tune/z1.yaml --out results/tune-z1
base: arm-output-feedback
set: ["plant=!UrdfArm {file: z1_description/urdf/z1.urdf}", controller.joint_scale.source=per_unit_effort]
space:
  controller.fuzzy.gamma: {low: 1.0e5, high: 5.0e7, log: true}
  controller.robust.gamma: {low: 3.0e4, high: 1.0e6, log: true}
  observer.eps: {low: 1.0e-3, high: 5.0e-3, log: true}
  controller.robust.eps0: {low: 1.0e-3, high: 2.0e-1, log: true}
  controller.gains.Q: {low: 10.0, high: 300.0, entries: [0, 1, 2, 3, 4, 5, 6]}  # the position weights of Q
trials: 60
seed: 0
sampler: tpe
