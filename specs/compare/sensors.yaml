# A comparison of your own (docs: baselines, "A spec of your own, worked through"): three controllers under the
# two sensor effects that matter most on hardware, on the tuned preset, 8 s per run.
base: tuned-output-feedback
set: [duration=8, steady_start=4]
controllers:
  fuzzy: []                                                         # the base's own controller, output feedback
  pd: ["controller=!Pd {kp: [150], kd: [120]}", feedback=output]    # torque gains [N m/rad, N m s/rad]
  computed-torque: ["controller=!ComputedTorque {kp: [150], kd: [120]}", feedback=state]
conditions:
  nominal: []                                                       # required: the budgets and the traces use it
  noise 1e-3 rad: [encoder.noise_std=0.001, encoder.seed=1]
  delay 1 ms: [encoder.delay_samples=1, encoder.sample_period=0.001]
