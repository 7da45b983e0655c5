# Resolved acceleration control (eq. 26, 15, 13) with an artificial repulsive force (section 4.3)
# on the seven-joint Panda: J^-1 is the dynamically consistent inverse and the posture
# acceleration acts in its null space.
# The Panda (assets/arms/panda.urdf: Franka's DH table, Gaz et al.'s inertias) starts with
# its tool point 5 cm above a 1e4 N/m table, pointing down.
# A 2 cm sphere floats 5 cm above the table, 10 cm along y from the start pose and 1 cm to the
# side of the tool's path (obstacle: [0.01, 0.1, -0.05, 0.02]: centre x y z in the task frame,
# radius). The stick moves the tool along +y at 0.1 m/s for 2 s, straight through the sphere's
# place. What you see: the tool tracks its command until it comes within rho0 = 5 cm of the
# sphere's surface, is pushed off to -x and around it, never closer than about 1.5 cm to its
# surface, and swings back onto the commanded line once past. Nothing touches the table.
duration: 4.0
seed: 1
arm: {model: assets/arms/panda.urdf, q0: [0.0, -0.4888, 0.0, -2.4342, 0.0, 1.9454, 0.7854]}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3, position: [0.4, 0, 0.3], size: [0.5, 0.6, 0.05]}
controller: {type: resolved_accel, gains: {obstacle: [0.01, 0.1, -0.05, 0.02]}}
input:
  - {t: 0.0, axes: [0, 0.5, 0, 0, 0, 0]}
  - {t: 2.0, axes: [0, 0, 0, 0, 0, 0]}

# What the run must show (forcelab test assets): nothing touches the table; the sphere pushes the
# tool more than 5 mm off its commanded line (x = 0) to -x while it passes (seen 25.6 mm), and
# it ends back on the line, within 2 mm of x = 0 over the last 0.5 s (seen 0.0 mm); no stop.
# (tests/app/test_arms.cpp checks its distance from the sphere.)
expect:
  - {count: contacts, equal: 0}
  - {signal: MezP, axis: x, stat: min, max: -0.005}
  - {signal: MezP, axis: x, stat: mean, last: 0.5, near: 0, tol: 0.002}
  - {safety_stop: none}
