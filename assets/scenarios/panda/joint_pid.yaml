# Joint-space PID position control with gravity compensation (eq. 23) on the seven-joint
# Panda, with the default gains, which forcelab sizes on each joint's effective inertia at q0
# (forcelab --list-controllers: 625/s^2 x I_j ...).
# The Panda (assets/arms/panda.urdf: Franka's DH table, Gaz et al.'s inertias) starts with
# its tool point 5 cm above a 1e4 N/m table, pointing down.
# The stick lowers it at 0.1 m/s, creeps at 1 cm/s and stops with the commanded point 1 mm
# below the table top. What you see: the joints follow the resolved command (qd_c = J^# xd_c,
# the minimum-norm rates, so the elbow is not commanded to move), touch down at about 1.37 s
# with a bounce, then the force climbs slowly while the integral winds up (about 3.5 N at 3 s,
# 6.7 N at 6 s) towards 1e4 N/m x 1 mm = 10 N. Joints 1 and 3 are nearly parallel here, so their
# effective inertia, and with it their default gains, are small: position control is soft, and it
# knows nothing of the surface.
duration: 6.0
seed: 1
arm: {model: assets/arms/panda.urdf, q0: [0.0, -0.4888, 0.0, -2.4342, 0.0, 1.9454, 0.7854]}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3, position: [0.4, 0, 0.3], size: [0.5, 0.6, 0.05]}
controller: {type: joint_pid}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}
  - {t: 0.4, axes: [0, 0, 0.05, 0, 0, 0]}
  - {t: 1.5, axes: [0, 0, 0, 0, 0, 0]}

# What the run must show (forcelab test assets; these were PandaScenarios' checks): touch-down
# near 1.37 s (within 0.05 s), then the force climbs slowly while the integral winds up, about
# 3.5 N at 3 s and 6.7 N at 6 s, towards 10 N and never past 12 N. Two windows that cannot both
# pass unless it climbs by at least 1.5 N: the mean over 2.75-3.25 s in [2, 4.5] N (seen 3.48)
# and over 5.5-6 s in [6, 10] N (seen 6.50).
expect:
  - {metric: first_contact, near: 1.37, tol: 0.05}
  - {signal: TrueForc, axis: z, stat: mean, from: 2.75, to: 3.25, min: 2, max: 4.5}
  - {signal: TrueForc, axis: z, stat: mean, from: 5.5, to: 6, min: 6, max: 10}
  - {signal: TrueForc, axis: z, stat: max, max: 12}
  - {safety_stop: none}
