# Pressing on a wall instead of a table: the task frame's +z points into the wall (+x world).
# The arm starts with the tool pointing along +x, 5 cm in front of the wall.
duration: 4.0
arm: {model: assets/arms/ddarm2.urdf, q0: [0.0, -0.45, 1.55, 0.0, -1.10, 0.0]}
surface: {type: wall, position: [1.0, 0.0, 0.6], size: [0.8, 0.8, 0.05], stiffness: 1.0e4}
controller: {type: integral}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}

# What the run must show (forcelab test assets; README "Scenarios as tests"). 10 N commanded
# (deflection 0.5 x max_force 20 N). The mean true force over the last 0.5 s within 0.2 N (2 %):
# the 0.1 N sensor noise moves a 0.5 s mean by about 0.01 N and the loop has settled 2 s after
# contact; the wall is 5 cm in front of the tool's centre, so the 1 cm tip touches it after
# 4 cm at 0.1 m/s plus the reader's first step: 0.35 s, within 0.03 s; the hybrid switch turns
# z to force control once.
expect:
  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 0.2}
  - {metric: first_contact, near: 0.35, tol: 0.03}
  - {count: mode_switches, equal: 1}
  - {count: contact_losses, max: 0}
  - {safety_stop: none}
