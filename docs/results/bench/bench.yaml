# spec hash edfa4bfc2dff46dd
set: []
last: []
duration: 6.0
steady_start: 3.0
tolerance: 0.01
lost_error: 0.5
chatter: 0.05
arms:
- name: panda
  plant: !UrdfArm
    file: panda_description/urdf/panda.urdf
    joints: []
    gravity: 9.81
  payload: 3.0
  hand: ''
  set: ['smoothness.rate_limit=[1000.0]']
- name: xarm7
  plant: !UrdfArm
    file: xarm_description/urdf/xarm7.urdf
    joints: []
    gravity: 9.81
  payload: 3.5
  hand: ''
  set: []
- name: ur5
  plant: !LibraryRobot
    name: ur5
  payload: 5.0
  hand: ''
  set: []
- name: ur10
  plant: !LibraryRobot
    name: ur10
  payload: 10.0
  hand: ''
  set: []
- name: z1
  plant: !UrdfArm
    file: z1_description/urdf/z1.urdf
    joints: []
    gravity: 9.81
  payload: 2.0
  hand: ''
  set: []
- name: so100
  plant: !UrdfArm
    file: so_arm_description/urdf/so100.urdf
    joints: []
    gravity: 9.81
  payload: 0.2
  hand: ''
  set: [payload.body=gripper]
controllers:
  generic:
    base: arm-sines-output-feedback
    compare: ''
    set: []
sensors:
  encoder: [encoder.counts_per_rev=131072, encoder.delay_samples=1]
  ideal: []
errors:
  none: []
  payload: [payload.mass=rated*0.5, payload.at_time=2.0]
combine: each
cases:
  count: 20
  seed: 0
  home_share: 0.5
  margin: 0.05
  velocity_share: 0.5
  sines:
    weight: 1.0
    components: 2
    amplitude: [0.03, 0.12]
    frequency: [0.34, 0.68]
  waypoints:
    weight: 1.0
    moves: 3
    step: [0.05, 0.25]
    move_time: [1.0, 1.6]
  task_space:
    weight: 0.0
    shapes: [circle, line]
    radius: [0.03, 0.08]
    length: [0.05, 0.15]
    time: [3.0, 5.0]
    knots: 17
run_timeout: 0.0
