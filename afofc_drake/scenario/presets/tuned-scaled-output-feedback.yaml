# The paper's arm and task under output feedback with the generic preset's structure (arm-output-feedback: the
# mass-matrix torque scale read at the reference, per-joint rule base, 1 kHz with a discrete plant), its gains from
# `afofc tune specs/tune/two-link-scaled-sensors.yaml` (trial 82, rounded to three digits): the worst of the nominal
# case, the comparison's three sensor errors and 2^17 counts read one tick late, each smooth over the whole run,
# within 250 N m. It reads the arm's mass matrix (model knowledge), where tuned-output-feedback is model-free.
description: the paper's arm, the generic structure (mass-matrix scale) tuned for real sensors, output feedback, 1 kHz
feedback: output
duration: 16.0
steady_start: 8.0
log_period: 0.01
plant: {l1: 1.0, l2: 1.0, m1: 4.0, m2: 4.0, vertical: false}
reference: {period: 8.0, amplitude: [1.0, 1.0], offset: [0.0, 0.0], wn: 2.0}
controller: !Fuzzy
  gains: {KP: [150.0], KD: [30.4], Q: [100.0, 1.0], phi_g0: 1.0}
  fuzzy: {gamma: 2.07e5, lo: -95.0, hi: 95.0, delta: 5.0, theta0: 0.0, rule_base: per_joint}
  robust: {gamma: 3.37e5, eps0: 0.00442, lo: -45.0, hi: 45.0, delta: 5.0, theta_s0: 0.0}
  joint_scale: {source: per_unit_mass_matrix, reference_inertia: 13.2, load_margin: 1.5, damping_frequency: 50.0,
                posture: reference}
observer: {eps: 0.0140, H1: [1.0], H2: [1.0]}
actuation: {limit: listed, values: [250.0, 250.0]}  # [N m] tuned-output-feedback's budget, as an actuator's limit
sampling: {period: 0.001, plant: discrete, discrete_approximation: lagged}
