# The comparison on the paper's two-link arm: 7 controllers x 10 conditions on the tuned preset.
# friction: viscous [N m s/rad] and Coulomb [N m] (tanh); payload: a point mass at the tip of link 2 (l2 = 1 m)
# while the arm moves, the steady window (t >= 8 s) measuring the re-adapted loop; delay: q read 1 ms late.
# Every controller runs the same plant, reference, sensing, logs and metrics; no controller's model changes
# with the plant. A per-joint list of one entry applies to every joint.
base: tuned-output-feedback
controllers:
  fuzzy-state-feedback: [feedback=state]
  fuzzy-output-feedback: [feedback=output]
  computed-torque: ["controller=!ComputedTorque {kp: [150], kd: [120]}", feedback=state]
  computed-torque-mass+30%: ["controller=!ComputedTorque {kp: [150], kd: [120], model_mass_scale: 1.3}", feedback=state]
  # PD's gains are torque gains [N m/rad, N m s/rad].
  pd: ["controller=!Pd {kp: [150], kd: [120]}", feedback=state]
  pd-output-feedback: ["controller=!Pd {kp: [150], kd: [120]}", feedback=output]
  slotine-li: ["controller=!SlotineLi {model_mass_scale: 1.3}", feedback=state]
conditions:
  nominal: []
  disturbance 10 N m, 0.5 Hz: [disturbance.kind=sinusoid, "disturbance.amplitude=[10]", disturbance.frequency=3.141592653589793]
  masses +30%: [plant.m1=5.2, plant.m2=5.2]
  masses -30%: [plant.m1=2.8, plant.m2=2.8]
  encoder 4096 counts/rev: [encoder.counts_per_rev=4096]
  noise 1e-3 rad: [encoder.noise_std=0.001, encoder.seed=1]
  actuator limit 150 N m: [actuation.limit=listed, "actuation.values=[150]"]
  friction: ["friction.viscous=[10.0]", "friction.coulomb=[10.0]"]
  payload 1 kg at the tip, t = 4 s: [payload.mass=1.0, "payload.offset=[1.0, 0.0, 0.0]", payload.at_time=4.0]
  delay 1 ms: [encoder.delay_samples=1, encoder.sample_period=0.001]
