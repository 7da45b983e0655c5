# Resolved acceleration control (eq. 26, 15, 13) with an artificial repulsive force (section 4.3,
# Khatib 1986). A 2 cm sphere floats 5 cm above the table, 10 cm along y from the start pose and
# 1 cm to the side of the tool's path (obstacle: [0.01, 0.1, -0.05, 0.02]: centre x y z in the
# task frame, radius). The stick moves the tool along +y at 0.1 m/s for 2 s, straight through the
# sphere's place. What you see: the tool tracks its command (MezP vs RefP) until it comes within
# rho0 = 5 cm of the sphere's surface, then is pushed off to -x and around it, never closer than
# about 1.5 cm to the surface, and swings back onto the commanded line once past. Nothing touches
# the table: this is the position-control law the paper describes, the "force" lives only in the
# controller's model of the world.
duration: 4.0
seed: 1
rates: {control: 300, sensor: 416, joystick: 30, interpolator: 150, physics: 3000}
arm: {model: assets/arms/ddarm2.urdf, q0: [0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0]}
actuator: {torque_scale: 1.0, torque_limit: [300, 300, 150, 40, 40, 40], friction: 0}
sensor: {noise: 0.1, drop: 4}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3}
teleop: {max_speed: 0.2, max_turn: 0.5, max_force: 20, max_torque: 2}
filters: {force_cutoff: 10}  # eq. 27: the default windows, 16.7 ms (10 ms on the wrist) at any rate
controller: {type: resolved_accel, gains: {obstacle: [0.01, 0.1, -0.05, 0.02]}}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0.5, 0, 0, 0, 0]}
  - {t: 2.0, axes: [0, 0, 0, 0, 0, 0]}

# What the run must show (forcelab test assets): nothing touches the table; the sphere pushes the
# tool off its commanded line (x = 0) to -x by more than 1 cm (seen 2.6 cm) while it passes, and
# it swings back onto the line and to its command's end, within 1 mm of x = 0 and y = 0.2 m over
# the last 0.5 s (seen 0.1 mm); no stop.
expect:
  - {count: contacts, equal: 0}
  - {signal: MezP, axis: x, stat: min, max: -0.01}
  - {signal: MezP, axis: x, stat: mean, last: 0.5, near: 0, tol: 0.001}
  - {signal: MezP, axis: y, stat: mean, last: 0.5, near: 0.2, tol: 0.001}
  - {safety_stop: none}
