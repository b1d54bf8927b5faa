# The comparison on any serial arm: the generic preset's fuzzy controller against computed torque, PD and
# Slotine-Li. Values sized by the arm: `field=effort*F` is F x each joint's effort limit [N m],
# `field=inertia*F` is F x each joint's M_jj at the home posture (gains per unit of inertia, as the fuzzy
# controller's), and `field=mass*F` is F x the arm's moving mass [kg] (the payload: 2 kg on the UR5). A condition
# or controller that cannot apply to the arm is a row with its reason.
base: arm-output-feedback
controllers:
  fuzzy-output-feedback: [feedback=output]
  fuzzy-state-feedback: [feedback=state]
  computed-torque: ["controller=!ComputedTorque {kp: [150], kd: [120]}", feedback=state]
  computed-torque-mass+30%: ["controller=!ComputedTorque {kp: [150], kd: [120], model_mass_scale: 1.3}", feedback=state]
  # PD's gains are torque gains: sized per unit of each joint's inertia.
  pd: ["controller=!Pd {}", feedback=state, controller.kp=inertia*57.0, controller.kd=inertia*46.0]
  pd-output-feedback: ["controller=!Pd {}", feedback=output, controller.kp=inertia*57.0, controller.kd=inertia*46.0]
  # Slotine-Li's adaptation is unstable at a fixed 5 ms step on the UR5 (its preset's): it runs error-controlled.
  slotine-li: ["controller=!SlotineLi {model_mass_scale: 1.3, Lambda: [10], gamma: [50]}", feedback=state,
               controller.K=inertia*150.0, simulator.use_error_control=true, simulator.accuracy=1.0e-4,
               simulator.max_step_size=0.005]
conditions:
  nominal: []
  disturbance 5% of effort, 0.5 Hz: [disturbance.kind=sinusoid, disturbance.amplitude=effort*0.05,
                                     disturbance.frequency=3.141592653589793]
  constant disturbance 5% of effort: [disturbance.kind=constant, disturbance.amplitude=effort*0.05]
  encoder 4096 counts/rev: [encoder.counts_per_rev=4096]
  noise 1e-3 rad: [encoder.noise_std=0.001, encoder.seed=1]
  actuator limit 50% of effort: [actuation.limit=listed, actuation.values=effort*0.5]
  friction 2% of effort: [friction.viscous=effort*0.02, friction.coulomb=effort*0.02]
  payload 12% of the arm's mass, t = 4 s: [payload.mass=mass*0.12, payload.at_time=4.0]
  delay 1 ms: [encoder.delay_samples=1, encoder.sample_period=0.001]
