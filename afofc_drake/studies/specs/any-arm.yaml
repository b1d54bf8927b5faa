# The comparison on any serial arm: the generic preset's fuzzy controller against computed torque, PD and
# Slotine-Li. Values sized by the arm: `field=effort*F` is F x each joint's effort limit [N m], and
# `field=inertia*F` is F x each joint's M_jj at the home posture (gains per unit of inertia, as the fuzzy
# controller's). A condition or controller that cannot apply to the arm is a row with its reason.
base: arm-output-feedback
controllers:
  fuzzy-output-feedback: [feedback=output]
  fuzzy-state-feedback: [feedback=state]
  computed-torque: [controller=computed-torque, feedback=state]
  computed-torque-mass+30%: [controller=computed-torque, feedback=state, computed_torque.model_mass_scale=1.3]
  pd: [controller=pd, feedback=state, gains.KP=inertia*57.0, gains.KD=inertia*46.0]
  pd-output-feedback: [controller=pd, feedback=output, gains.KP=inertia*57.0, gains.KD=inertia*46.0]
  # Slotine-Li's adaptation is unstable at a fixed 5 ms step on the UR5 (its preset's): it runs error-controlled.
  slotine-li: [controller=slotine-li, feedback=state, slotine_li.model_mass_scale=1.3, "slotine_li.Lambda=[10]",
               slotine_li.K=inertia*150.0, "slotine_li.gamma=[50]", simulator.use_error_control=true,
               simulator.accuracy=1.0e-4, simulator.max_step_size=0.005]
conditions:
  nominal: []
  disturbance 5% of effort, 0.5 Hz: [disturbance.kind=sinusoid, disturbance.amplitude=effort*0.05,
                                     disturbance.frequency=3.141592653589793]
  constant disturbance 5% of effort: [disturbance.kind=constant, disturbance.amplitude=effort*0.05]
  encoder 4096 counts/rev: [encoder.counts_per_rev=4096]
  noise 1e-3 rad: [encoder.noise_std=0.001, encoder.seed=1]
  actuator limit 50% of effort: [actuation.limit=listed, actuation.values=effort*0.5]
  friction 2% of effort: [friction.viscous=effort*0.02, friction.coulomb=effort*0.02]
  payload 2 kg, t = 4 s: [payload.mass=2.0, payload.at_time=4.0]
  delay 1 ms: [encoder.delay_samples=1, encoder.sample_period=0.001]
