# Second-order impedance control with the steady-state approximation (eq. 22) on the
# seven-joint Panda: no Jacobian inverse, no inverse dynamics, a constant diagonal Lambda.
# The Panda (assets/arms/panda.urdf: Franka's DH table, Gaz et al.'s inertias) starts with
# its tool point 5 cm above a 1e4 N/m table, pointing down.
# The stick lowers it at 0.1 m/s, creeps at 1 cm/s and stops with the commanded point 7.7 mm
# below the table top. The posture task goes through the kinematic projector (the law has no
# dynamics). What you see: contact at 1.4 s without a bounce and a press that settles at
# K k_e/(K + k_e) 7.7 mm = 10 N (K 1500 N/m): in steady state the law is exactly the target spring.
duration: 4.0
seed: 1
arm: {model: assets/arms/panda.urdf, q0: [0.0, -0.4888, 0.0, -2.4342, 0.0, 1.9454, 0.7854]}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3, position: [0.4, 0, 0.3], size: [0.5, 0.6, 0.05]}
controller: {type: impedance_ss}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}
  - {t: 0.4, axes: [0, 0, 0.05, 0, 0, 0]}
  - {t: 2.14, axes: [0, 0, 0, 0, 0, 0]}

# What the run must show (forcelab test assets): contact at 1.4 s (the creep at 1 cm/s: within
# 0.05 s, 0.5 mm) without a bounce, and a press where the impedance spring in series with the
# table puts it: 10 N over 3-4 s within 0.5 N (the spring's force K (RefP - MezP) is read through
# 16-bit resolvers and the creep's end sets the depth; seen 10.04-10.08 N); no switch, no stop.
# (tests/app/test_arms.cpp checks the force against K (RefP_z - MezP_z) itself.)
expect:
  - {metric: first_contact, near: 1.4, tol: 0.05}
  - {count: contact_losses, max: 0}
  - {count: mode_switches, equal: 0}
  - {signal: TrueForc, axis: z, stat: mean, from: 3, to: 4, near: 10, tol: 0.5}
  - {safety_stop: none}
