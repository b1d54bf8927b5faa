# two-link-robust.yaml with the chatter constraint: does a setting exist whose torque is smooth (at most 5 % of
# each joint's power above 20 Hz) in the nominal case and under the encoder, the noise and the delay alike? The
# constraint takes the largest share over the four conditions (docs: tuning with Optuna).
# afofc tune specs/tune/two-link-robust-smooth.yaml --out results/tune-two-link-robust-smooth
base: tuned-nominal-output-feedback
set: [sampling.period=0.001, sampling.plant=discrete]
space:
  controller.fuzzy.gamma: {low: 1.0e6, high: 5.0e7, log: true}     # Gd
  controller.robust.gamma: {low: 1.0e5, high: 3.0e6, log: true}    # Gs
  # eps and eps0 up to 30 and 20 ms (10 and 5 before): all 50 trials of the narrower space chattered, the least at
  # eps 9.3 ms and eps0 4.6 ms, against its top (docs: tune)
  observer.eps: {low: 1.0e-3, high: 3.0e-2, log: true}  # [s]
  controller.robust.eps0: {low: 3.0e-4, high: 2.0e-2, log: true}  # [s]
  controller.gains.Q: {low: 10.0, high: 120.0, entries: [0, 1]}    # the position weights of Q
conditions:  # as the default comparison's (afofc compare): the trial's objective is the worst of them
  nominal: []
  encoder 4096 counts/rev: [encoder.counts_per_rev=4096]
  noise 1e-3 rad: [encoder.noise_std=0.001, encoder.seed=1]
  delay 1 ms: [encoder.delay_samples=1, encoder.sample_period=0.001]
aggregate: worst
trials: 50
seed: 0
sampler: tpe
peak_torque_limit: 250.0  # [N m] the preset's budget S = S1 + S2
constraints: {chatter: 0.05}  # [-] every joint at most 5 % of its torque power above 20 Hz, in every condition
