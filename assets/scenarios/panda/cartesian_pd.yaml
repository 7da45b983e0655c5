# First-order impedance / Cartesian PD (eq. 25) on every axis of the seven-joint Panda, no force
# control, with the null-space posture task.
# The Panda (assets/arms/panda.urdf: Franka's DH table, Gaz et al.'s inertias) starts with
# its tool point 5 cm above a 1e4 N/m table, pointing down.
# The tool is pushed into the table until the commanded point stops (deflection back to 0 at
# 0.55 s). What you see: contact at 0.51 s and a steady press of Kp k_e/(Kp + k_e) times the
# commanded penetration (1500 N/m in series with 1e4 N/m, 6.7 mm: 8.7 N).
duration: 4.0
seed: 1
arm: {model: assets/arms/panda.urdf, q0: [0.0, -0.4888, 0.0, -2.4342, 0.0, 1.9454, 0.7854]}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3, position: [0.4, 0, 0.3], size: [0.5, 0.6, 0.05]}
controller: {type: cartesian_pd}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}    # 0.1 m/s down
  - {t: 0.55, axes: [0, 0, 0, 0, 0, 0]}     # stop: the commanded point is past the table top

# What the run must show (forcelab test assets): contact at 0.51 s (within 0.02 s) and a steady
# press of 8.7 N over 3-4 s: Kp k_e/(Kp + k_e) = 1304 N/m times the commanded 6.7 mm (RefP z),
# within 0.36 N (3 % + 0.1 N, the offset read through 16-bit resolvers; seen 8.73 N); no loss, no
# stop. (tests/app/test_arms.cpp checks the force against the penetration itself.)
expect:
  - {metric: first_contact, near: 0.5, tol: 0.02}
  - {count: contact_losses, max: 0}
  - {signal: TrueForc, axis: z, stat: mean, from: 3, to: 4, near: 8.7, tol: 0.36}
  - {safety_stop: none}
