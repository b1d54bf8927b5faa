# The paper's arm under output feedback, tuned for the sensors a researcher has: tuned-output-feedback's structure
# on the 1 kHz clock, with the observer discretised by the bilinear map, searched for the worst of the nominal case,
# the default comparison's three sensor errors and a realistic encoder (2^17 counts a turn read one tick late),
# each held over the whole run, start included, to at most 5 % of each joint's torque power above 20 Hz (the
# bench's rule; docs: tuning with Optuna). Its best trial tracks to 0.21 rad, far from the 0.01 rad target: no
# setting of this space is both smooth and close under all five (docs: tune, the shipped specs).
# afofc tune specs/tune/two-link-sensors.yaml --out results/tune-two-link-sensors
base: tuned-output-feedback
set: [observer.discretisation=tustin]
space:
  controller.fuzzy.gamma: {low: 1.0e5, high: 3.0e7, log: true}     # Gd
  controller.robust.gamma: {low: 1.0e4, high: 3.0e6, log: true}    # Gs
  observer.eps: {low: 2.0e-3, high: 3.0e-2, log: true}  # [s]
  controller.robust.eps0: {low: 3.0e-4, high: 3.0e-2, log: true}
  controller.gains.Q: {low: 10.0, high: 120.0, entries: [0, 1]}    # the position weights of Q
  controller.gains.KD: {low: 30.0, high: 240.0, entries: [0, 1]}   # [N m s/rad]
conditions:
  nominal: []
  encoder 4096 counts/rev: [encoder.counts_per_rev=4096]
  noise 1e-3 rad: [encoder.noise_std=0.001, encoder.seed=1]
  delay 1 ms: [encoder.delay_samples=1, encoder.sample_period=0.001]
  encoder 2^17, one tick late: [encoder.counts_per_rev=131072, encoder.delay_samples=1]
aggregate: worst
trials: 60
seed: 0
sampler: tpe
peak_torque_limit: 250.0  # [N m] the preset's budget S = S1 + S2
constraints: {chatter: 0.05, window: run}
