# Joint-space computed torque (eq. 24): u = qdd_c + Komega (qd_c - qd) + Ktheta (q_c - q),
# tau = D u + h + g. Joint commands come from the stick's tool velocity through J^-1. The arm
# starts 5 cm above a 1e4 N/m table, is lowered at 0.1 m/s, creeps at 1 cm/s and stops with the
# commanded point 3 mm below the table top. What you see: the model-based law tracks the
# approach closely (each joint a critically damped 20 rad/s loop), touches down without a bounce,
# and presses with the Cartesian stiffness the joint gains give at the tool, about
# Lambda_z Ktheta = 12.6 kg x 400 1/s^2 = 5000 N/m in series with the table: about 10 N. There is
# no integral: the force is proportional to how far the command went past the surface.
duration: 4.0
seed: 1
rates: {control: 300, sensor: 416, joystick: 30, interpolator: 150, physics: 3000}
arm: {model: assets/arms/ddarm2.urdf, q0: [0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0]}
actuator: {torque_scale: 1.0, torque_limit: [300, 300, 150, 40, 40, 40], friction: 0}
sensor: {noise: 0.1, drop: 4}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3}
teleop: {max_speed: 0.2, max_turn: 0.5, max_force: 20, max_torque: 2}
filters: {force_cutoff: 10}  # eq. 27: the default windows, 16.7 ms (10 ms on the wrist) at any rate
controller: {type: joint_computed_torque}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}
  - {t: 0.4, axes: [0, 0, 0.05, 0, 0, 0]}
  - {t: 1.7, axes: [0, 0, 0, 0, 0, 0]}

# What the run must show (forcelab test assets): touch-down at 1.41 s (within 0.05 s: 0.5 mm of
# creep) without a bounce, and a stiff, steady press of about 10 N: the last 0.5 s mean within
# 1 N (the Cartesian stiffness Lambda_z Ktheta is an estimate at the start pose; seen 9.2 N) and
# its std dev below 0.2 N (twice the sensor noise; no integral, nothing winds up; seen 0.1 N).
expect:
  - {count: mode_switches, equal: 0}
  - {metric: first_contact, near: 1.41, tol: 0.05}
  - {count: contact_losses, max: 0}
  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 1}
  - {signal: TrueForc, axis: z, stat: std, last: 0.5, max: 0.2}
  - {safety_stop: none}
