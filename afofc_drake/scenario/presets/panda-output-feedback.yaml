# The generic arm preset (arm-output-feedback) on the Franka Panda through its driver, `driver: !Panda {}` (issue 44;
# docs: On a Franka): gravity compensation, libfranka's 1000 N m/s torque-rate limit and 100 Hz low-pass, a lost
# command reused and a stop after 20 in a row, expiry to damping after 0.1 s; the same blocks in `afofc run` and
# `afofc arm`.
# - The adaptation Gd 1e5 and the robust term's gamma 3e4 (panda-sines-output-feedback's; the generic preset's are
#   3e6 and 3e5). Measured (docs: On a Franka): at 3e6 the commanded torque climbs faster than 1000 N m/s in the first
#   0.1 s, from an error below a milliradian (the adaptation's rate, not the error, sets the torque's); the rate
#   limit holds the applied torque back while the error and the adaptation grow, and the loop winds up, lost within
#   the first second. At 3e5 the start passes, but the burst that both gains show between 2 and 4 s without a driver
#   outruns the limit and the arm is lost. At 1e5 neither: the driver adds g(q), so the adaptation has only the rest
#   of the load to learn, and the torque's rate stays below the limit at every tick after the first second.
# - Everything else as arm-output-feedback (its observer, gains, sampling, and since the cure's seventh round its
#   scale: K read at the reference's q_d every tick, damping at 50 rad/s; on issue 33's scale, read once at the
#   offset with damping at 20 rad/s, it tracked ten times less closely and was past 0.01 rad through a 30 Hz
#   low-pass, drake-franka-driver's default).
description: the Franka Panda through its driver (!Panda), generic arm preset with slower adaptation (Gd 1e5, robust gamma 3e4), output feedback, discrete at 1 kHz
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant: !UrdfArm {file: panda_description/urdf/panda.urdf}
reference: {period: 8.0, amplitude: [0.5], offset: [], wn: 2.0}
controller: !Fuzzy
  gains: {KP: [150.0], KD: [120.0], Q: [100.0, 1.0], phi_g0: 1.0}
  fuzzy: {gamma: 1.0e5, lo: -95.0, hi: 95.0, delta: 5.0, theta0: 0.0, rule_base: per_joint}
  robust: {gamma: 3.0e4, eps0: 0.006, lo: -45.0, hi: 45.0, delta: 5.0, theta_s0: 0.0}
  joint_scale: {source: per_unit_mass_matrix, reference_inertia: 2.62, load_margin: 1.5, damping_frequency: 50.0,
                posture: reference}
observer: {eps: 0.001, H1: [1.0], H2: [1.0]}
actuation: {limit: declared}  # the file's effort limits, where it declares them
disturbance: {kind: none, amplitude: [0.0]}
sampling: {period: 0.001, plant: discrete, discrete_approximation: lagged}
simulator: {integration_scheme: runge_kutta3, max_step_size: 0.005, accuracy: 1.0e-4, use_error_control: true}
driver: !Panda {}
