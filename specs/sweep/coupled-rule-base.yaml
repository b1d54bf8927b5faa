# A rule base in which each joint reads every joint: the generic preset's per-joint rules against the additive
# rule base (25 n^2 consequents), on each coupled arm at its searched home posture, in the preset's discrete form.
# afofc sweep specs/sweep/coupled-rule-base.yaml --out results/coupled-rule-base
# Measured at the generic preset's previous gains and scale (set below), before specs/sweep/generic-gains.yaml
# raised them.
base: arm-output-feedback
set: ["observer.eps=0.0025", "controller.gains.Q=[30.0, 1.0]", "controller.fuzzy.gamma=1.0e6",
      "controller.joint_scale.source=per_unit_inertia",
      "controller.robust.eps0=0.002", "controller.joint_scale.load_margin=2.0",
      "controller.joint_scale.damping_frequency=0.0",
      "controller.joint_scale.posture=centre"]  # the preset's scale when this sweep ran
grid:
  plant:
    - "!UrdfArm {file: panda_description/urdf/panda.urdf}"
    - "!UrdfArm {file: xarm_description/urdf/xarm7.urdf}"
    - "!UrdfArm {file: z1_description/urdf/z1.urdf}"
    - "!UrdfArm {file: so_arm_description/urdf/so100.urdf}"
  controller.fuzzy.rule_base: [per_joint, additive]
