# Proportional force control (eq. 1) on the seven-joint Panda, approach and press.
# The Panda (assets/arms/panda.urdf: Franka's DH table, Gaz et al.'s inertias) starts with
# its tool point 5 cm above a 1e4 N/m table, pointing down.
# What you see: contact at 0.51 s, one switch to force control, and the press settles on 10 N
# (torque_scale 1: no steady-state error to see; set actuator.torque_scale 0.85 for eq. 1's).
# The null-space posture task (gains Kn, Dn) holds the elbow where it started.
duration: 4.0
seed: 1
arm: {model: assets/arms/panda.urdf, q0: [0.0, -0.4888, 0.0, -2.4342, 0.0, 1.9454, 0.7854]}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3, position: [0.4, 0, 0.3], size: [0.5, 0.6, 0.05]}
controller: {type: proportional}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}    # 0.1 m/s down in free space, 10 N once in contact

# What the run must show (forcelab test assets; these were PandaScenarios' checks): contact at
# 0.51 s (5 cm at 0.1 m/s, the tip's 1 cm radius and the sampling: within 0.02 s), one switch to
# force control, no contact loss, no stop, and 10 N in steady state: the mean true force over
# 3-4 s within 0.2 N (every one of these laws has zero steady-state error at torque_scale 1,
# proportional included: its feedforward carries f_c; the 0.1 N noise moves a 1 s mean by about
# 0.01 N; seen 9.998-10.007 N).
expect:
  - {metric: first_contact, near: 0.5, tol: 0.02}
  - {count: mode_switches, equal: 1}
  - {count: contact_losses, max: 0}
  - {signal: TrueForc, axis: z, stat: mean, from: 3, to: 4, near: 10, tol: 0.2}
  - {safety_stop: none}
