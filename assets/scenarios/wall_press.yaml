# Pressing on a wall instead of a table: the task frame's +z points into the wall (+x world).
# The arm starts with the tool pointing along +x, 5 cm in front of the wall.
duration: 4.0
arm: {model: assets/arms/ddarm2.urdf, q0: [0.0, -0.45, 1.55, 0.0, -1.10, 0.0]}
surface: {type: wall, position: [1.0, 0.0, 0.6], size: [0.8, 0.8, 0.05], stiffness: 1.0e4}
controller: {type: integral}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}
