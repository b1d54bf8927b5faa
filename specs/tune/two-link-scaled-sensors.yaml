# The paper's arm under output feedback with the generic preset's structure (arm-output-feedback: the mass-matrix
# torque scale read at the reference, per-joint rule base, 1 kHz), tuned for the sensors a researcher
# has: the worst of the nominal case, the default comparison's three sensor errors and a realistic encoder (2^17
# counts a turn read one tick late), each held over the whole run, start included, to at most 5 % of each joint's
# torque power above 20 Hz, within tuned-output-feedback's peak torque of 250 N m. The scale's M_ref is searched:
# it sets the loop's torque per unit of u (docs: tune, the shipped specs). Its best is tuned-scaled-output-feedback.
# afofc tune specs/tune/two-link-scaled-sensors.yaml --out results/tune-two-link-scaled-sensors
base: arm-output-feedback
set: ["plant=!TwoLinkArm {l1: 1.0, l2: 1.0, m1: 4.0, m2: 4.0, vertical: false}",
      "reference={period: 8.0, amplitude: [1.0, 1.0], offset: [0.0, 0.0], wn: 2.0}"]  # tuned-output-feedback's
space:
  controller.fuzzy.gamma: {low: 1.0e5, high: 1.0e7, log: true}     # Gd
  controller.robust.gamma: {low: 1.0e4, high: 3.0e6, log: true}    # Gs
  observer.eps: {low: 3.0e-3, high: 3.0e-2, log: true}  # [s]
  controller.robust.eps0: {low: 1.0e-3, high: 3.0e-2, log: true}
  controller.joint_scale.reference_inertia: {low: 2.62, high: 40.0, log: true}  # [kg m^2] M_ref
  controller.gains.KD: {low: 30.0, high: 240.0, entries: [0, 1]}   # [N m s/rad]
conditions:
  nominal: []
  encoder 4096 counts/rev: [encoder.counts_per_rev=4096]
  noise 1e-3 rad: [encoder.noise_std=0.001, encoder.seed=1]
  delay 1 ms: [encoder.delay_samples=1, encoder.sample_period=0.001]
  encoder 2^17, one tick late: [encoder.counts_per_rev=131072, encoder.delay_samples=1]
aggregate: worst
trials: 120
seed: 0
sampler: tpe
peak_torque_limit: 250.0  # [N m] tuned-output-feedback's budget S = S1 + S2
constraints: {chatter: 0.05, window: run}
