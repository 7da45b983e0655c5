# Approach and press: the arm starts 5 cm above a 1e4 N/m table, the scripted stick pushes it down
# at 0.1 m/s; on contact the hybrid switch (2 N / 1 N) turns z to force control and the same
# deflection becomes a 10 N force command, tracked by integral force control (eq. 2).
duration: 4.0
seed: 1
rates: {control: 300, sensor: 416, joystick: 30, interpolator: 150, physics: 3000}
arm: {model: assets/arms/ddarm2.urdf, q0: [0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0]}
actuator: {torque_scale: 1.0, torque_limit: [300, 300, 150, 40, 40, 40], friction: 0}
sensor: {noise: 0.1, drop: 4}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3}
teleop: {max_speed: 0.2, max_turn: 0.5, max_force: 20, max_torque: 2}
filters: {force_cutoff: 10}  # eq. 27: the default windows, 16.7 ms (10 ms on the wrist) at any rate
controller: {type: integral}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}
