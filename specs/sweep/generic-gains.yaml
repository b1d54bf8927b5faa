# The generic preset's gains: the observer's eps and the adaptation's speed (Q's position weight, Gd) on seven
# arms and the three-link example, in the preset's discrete form. The preset takes the grid's best worst-arm row
# (eps 0.001, Q 1000, Gd 1e8); the rows around it show how far each gain carries. Before this sweep the preset had
# eps 0.0025, Q 30 and Gd 1e6, the UR5's gains (docs: arms).
# afofc sweep specs/sweep/generic-gains.yaml --out results/generic-gains
base: arm-output-feedback
set: [controller.joint_scale.source=per_unit_inertia,
      "controller.robust.eps0=0.002", "controller.joint_scale.load_margin=2.0",
      "controller.joint_scale.damping_frequency=0.0",
      "controller.joint_scale.posture=centre"]  # the preset's scale when this sweep ran (before docs: smooth)
grid:
  plant:
    - "!UrdfArm {file: panda_description/urdf/panda.urdf}"
    - "!UrdfArm {file: xarm_description/urdf/xarm7.urdf}"
    - "!UrdfArm {file: z1_description/urdf/z1.urdf}"
    - "!UrdfArm {file: so_arm_description/urdf/so100.urdf}"
    - "!LibraryRobot {name: ur3}"
    - "!LibraryRobot {name: ur5}"
    - "!LibraryRobot {name: ur10}"
    - "!UrdfArm {file: examples/three_link_arm.urdf}"
  observer.eps: [0.001, 0.0015]
  controller.gains.Q: [[300.0, 1.0], [1000.0, 1.0]]
  controller.fuzzy.gamma: [2.0e7, 1.0e8]
