# What carries the generic preset to strongly coupled 7-joint arms: the joint scale, on each arm at its searched
# home posture, in the preset's discrete form. Every scale keeps the preset's budget rule (twice the load).
# afofc sweep specs/sweep/coupled-arms.yaml --out results/coupled-arms
# Measured at the generic preset's previous gains and scale (set below), before specs/sweep/generic-gains.yaml
# raised them.
base: arm-output-feedback
set: ["observer.eps=0.0025", "controller.gains.Q=[30.0, 1.0]", "controller.fuzzy.gamma=1.0e6",
      "controller.robust.eps0=0.002", "controller.joint_scale.load_margin=2.0",
      "controller.joint_scale.damping_frequency=0.0",
      "controller.joint_scale.posture=centre"]
grid:
  plant:
    - "!UrdfArm {file: panda_description/urdf/panda.urdf}"
    - "!UrdfArm {file: xarm_description/urdf/xarm7.urdf}"
    - "!UrdfArm {file: z1_description/urdf/z1.urdf}"
    - "!UrdfArm {file: so_arm_description/urdf/so100.urdf}"
  controller.joint_scale.source: [per_unit_inertia, per_unit_inverse_inertia, per_unit_effort]
