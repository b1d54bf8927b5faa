# The home posture on the Panda: the searched least-coupled posture ([]) against the Panda's usual ready posture,
# under each joint scale and with each rule base (per-joint, additive), in the generic preset's discrete form.
# afofc sweep specs/sweep/panda-home.yaml --out results/panda-home
# Measured at the generic preset's previous gains and scale (set below), before specs/sweep/generic-gains.yaml
# raised them.
base: arm-output-feedback
set: ["plant=!UrdfArm {file: panda_description/urdf/panda.urdf}",
      "observer.eps=0.0025", "controller.gains.Q=[30.0, 1.0]", "controller.fuzzy.gamma=1.0e6",
      "controller.robust.eps0=0.002", "controller.joint_scale.load_margin=2.0",
      "controller.joint_scale.damping_frequency=0.0",
      "controller.joint_scale.posture=centre"]
grid:
  reference.offset: [[], [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]]
  controller.joint_scale.source: [per_unit_inertia, per_unit_inverse_inertia, per_unit_effort]
  controller.fuzzy.rule_base: [per_joint, additive]
