# The paper's arm under output feedback: the tuned preset's structure, its gains searched.
# afofc tune specs/tune/two-link-output-feedback.yaml --out results/tune-two-link
base: tuned-nominal-output-feedback
space:
  controller.fuzzy.gamma: {low: 1.0e6, high: 2.0e7, log: true}     # Gd
  controller.robust.gamma: {low: 1.0e5, high: 2.0e6, log: true}    # Gs
  observer.eps: {low: 1.0e-3, high: 4.0e-3, log: true}  # [s]
  controller.robust.eps0: {low: 5.0e-4, high: 5.0e-3, log: true}
  controller.gains.Q: {low: 10.0, high: 80.0, entries: [0, 1]}     # the position weights of Q
trials: 40
seed: 0
sampler: tpe
peak_torque_limit: 250.0  # [N m] the preset's budget S = S1 + S2
constraints: {chatter: 0.05}  # [-] every joint at most 5 % of its torque power above 20 Hz (docs: smooth torque)
