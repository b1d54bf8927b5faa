# The generalisation benchmark of issue 43: the generic preset on six arms, at 20 homes drawn in the middle half of
# each joint range, each on a smooth task that starts at rest there (multi-sines and minimum-jerk moves), under
# ideal sensing, an encoder of 2^17 counts a turn read one tick late, and a payload of half the arm's rated payload
# grasped mid-run that no controller is told of. Each run judged over the whole run, start included (docs: bench).
# afofc bench specs/bench/default.yaml --out results/bench   (docs/results/bench/: research/refresh_bench.sh)
duration: 6.0  # [s] a 2-core machine runs the 360 runs in about 15 min at this length
steady_start: 3.0  # [s] the steady window holds the slowest sine's whole period (frequencies >= 1/3 Hz)
tolerance: 0.01  # [rad]
chatter: 0.05  # [-]
# A run whose error passes 0.5 rad on a joint is lost (its status, its replay's too): the tasks move at most
# 0.25 rad a move and 0.24 rad about home, and under the default 3 rad the UR10's wrist that let its payload fall
# hung 0.5 to 1.4 rad off its task and printed ok.
lost_error: 0.5  # [rad]
arms:
  # Rated payloads from the makers' data sheets: Panda 3 kg, xArm7 3.5 kg, UR5 5 kg, UR10 10 kg, Z1 2 kg; the SO-100
  # (a hobby arm of STS3215 servos) has no rated payload: 0.2 kg, about what its users report it lifts at reach.
  - {name: panda, plant: !UrdfArm {file: panda_description/urdf/panda.urdf}, payload: 3.0,
     set: ["smoothness.rate_limit=[1000.0]"]}  # libfranka's torque-rate limit, every joint
  - {name: xarm7, plant: !UrdfArm {file: xarm_description/urdf/xarm7.urdf}, payload: 3.5}
  - {name: ur5, plant: !LibraryRobot {name: ur5}, payload: 5.0}
  - {name: ur10, plant: !LibraryRobot {name: ur10}, payload: 10.0}
  - {name: z1, plant: !UrdfArm {file: z1_description/urdf/z1.urdf}, payload: 2.0}
  # The SO-100's file ends at its gripper's moving jaw: the payload is held by the gripper's body, not on the jaw.
  - {name: so100, plant: !UrdfArm {file: so_arm_description/urdf/so100.urdf}, payload: 0.2,
     set: [payload.body=gripper]}
controllers:
  generic: {base: arm-sines-output-feedback}  # the generic preset for smooth tasks
sensors:
  ideal: []
  encoder: [encoder.counts_per_rev=131072, encoder.delay_samples=1]  # 2^17 counts a turn, read one tick late
errors:
  none: []
  payload: [payload.mass=rated*0.5, payload.at_time=2.0]  # half the rated payload, grasped at 2 s
combine: each  # ideal / none, encoder / none, ideal / payload
cases:
  count: 20
  seed: 0
  home_share: 0.5  # the middle half of each joint range
  margin: 0.05  # [rad] inside each limit
  velocity_share: 0.5
  sines: {weight: 1.0, components: 2, amplitude: [0.03, 0.12], frequency: [0.34, 0.68]}
  waypoints: {weight: 1.0, moves: 3, step: [0.05, 0.25], move_time: [1.0, 1.6]}
