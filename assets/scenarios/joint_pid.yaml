# Joint-space PID position control with gravity compensation (eq. 23, the paper's pdg() plus an
# integral). The stick's tool velocity is resolved into joint rates (qd_c = J^-1 xd_c) and
# integrated into joint commands. The arm starts 5 cm above a 1e4 N/m table, is lowered at
# 0.1 m/s, creeps at 1 cm/s and stops with the commanded point 1 mm below the table top.
# What you see: a stiff approach, then on contact the force first rises to what the joint
# stiffness gives (about 4 N) and then keeps climbing over the next seconds while the integral
# winds up (7 N at 2.5 s, 9.3 N at 4 s), towards the tool pushed all the way to its command:
# 1e4 N/m x 1 mm = 10 N. (The default gains scale with each joint's inertia: forcelab
# --list-controllers.)
# Position control knows nothing of the surface: the force is set by where the surface is, the
# paper's reason why joint control does not combine with force control.
duration: 4.0
seed: 1
rates: {control: 300, sensor: 416, joystick: 30, interpolator: 150, physics: 3000}
arm: {model: assets/arms/ddarm2.urdf, q0: [0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0]}
actuator: {torque_scale: 1.0, torque_limit: [300, 300, 150, 40, 40, 40], friction: 0}
sensor: {noise: 0.1, drop: 4}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3}
teleop: {max_speed: 0.2, max_turn: 0.5, max_force: 20, max_torque: 2}
filters: {force_cutoff: 10}  # eq. 27: the default windows, 16.7 ms (10 ms on the wrist) at any rate
controller: {type: joint_pid}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}
  - {t: 0.4, axes: [0, 0, 0.05, 0, 0, 0]}
  - {t: 1.5, axes: [0, 0, 0, 0, 0, 0]}

# What the run must show (forcelab test assets): position control knows nothing of the surface,
# so the force climbs while the integral winds up: about 4 N after the touch-down (1.35 s), 7 N
# at 2.5 s and 9.3 N at 4 s. Checked as two windows that cannot both pass unless it climbs: the
# mean over 2.25-2.75 s in [5.5, 8] N (seen 7.04) and over the last 0.5 s in [8.5, 10] N (seen
# 9.06; 10 N is the command's 1 mm into 1e4 N/m, never passed); no switch, no loss, no stop.
expect:
  - {count: mode_switches, equal: 0}
  - {metric: first_contact, near: 1.35, tol: 0.05}
  - {signal: TrueForc, axis: z, stat: mean, from: 2.25, to: 2.75, min: 5.5, max: 8}
  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, min: 8.5, max: 10}
  - {count: contact_losses, max: 0}
  - {safety_stop: none}
