# Joint-space computed torque (eq. 24) on the seven-joint Panda: tau = D (qdd_c + Komega
# (qd_c - qd) + Ktheta (q_c - q)) + h + g, each joint a critically damped 20 rad/s loop whatever
# the arm (D carries its inertia).
# The Panda (assets/arms/panda.urdf: Franka's DH table, Gaz et al.'s inertias) starts with
# its tool point 5 cm above a 1e4 N/m table, pointing down.
# The stick lowers it at 0.1 m/s, creeps at 1 cm/s and stops with the commanded point 6 mm below
# the table top. What you see: the approach tracks closely, touches down at 1.4 s without a
# bounce, and presses with the stiffness the joint gains give at the tool in series with the
# table: about 10 N, proportional to how far the command went past the surface (no integral).
duration: 4.0
seed: 1
arm: {model: assets/arms/panda.urdf, q0: [0.0, -0.4888, 0.0, -2.4342, 0.0, 1.9454, 0.7854]}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3, position: [0.4, 0, 0.3], size: [0.5, 0.6, 0.05]}
controller: {type: joint_computed_torque}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}
  - {t: 0.4, axes: [0, 0, 0.05, 0, 0, 0]}
  - {t: 2.0, axes: [0, 0, 0, 0, 0, 0]}

# What the run must show (forcelab test assets; these were PandaScenarios' checks): touch-down at
# 1.41 s (within 0.05 s) without a bounce and a stiff, steady press of about 10 N: the 3-4 s mean
# within 1 N (the joint gains' stiffness at the tool in series with the table; seen 10.12 N) and
# its std dev below 0.2 N (twice the sensor noise; seen 0.045 N); no stop.
expect:
  - {metric: first_contact, near: 1.41, tol: 0.05}
  - {count: contact_losses, max: 0}
  - {signal: TrueForc, axis: z, stat: mean, from: 3, to: 4, near: 10, tol: 1}
  - {signal: TrueForc, axis: z, stat: std, from: 3, to: 4, max: 0.2}
  - {safety_stop: none}
