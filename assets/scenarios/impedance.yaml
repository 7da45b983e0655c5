# Second-order impedance control with full dynamics compensation (eq. 20/21). The arm starts 5 cm
# above a 1e4 N/m table; the scripted stick lowers it at 0.1 m/s, then creeps at 1 cm/s and stops
# with the commanded tool point 11 mm below the table top. There is no hybrid switch: every axis
# follows the target impedance M xdd = C dxdot + K dx - f_m (M 10 kg, C 200 N s/m, K 1000 N/m).
# What you see: a smooth, unhurried approach that tracks the stick (dynamics are compensated),
# contact without a bounce, and a press that settles where the impedance spring in series with
# the table puts it, K k_e/(K + k_e) 11 mm = 10 N (the log's MezForc[2]). Velocity errors are
# damped, so the force stays steady while the tool stops. A stiffer K presses harder for the
# same command, a smaller M makes the contact force feedback act more (and sooner unstable).
duration: 4.0
seed: 1
rates: {control: 300, sensor: 416, joystick: 30, interpolator: 150, physics: 3000}
arm: {model: assets/arms/ddarm2.urdf, q0: [0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0]}
actuator: {torque_scale: 1.0, torque_limit: [300, 300, 150, 40, 40, 40], friction: 0}
sensor: {noise: 0.1, drop: 4}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3}
teleop: {max_speed: 0.2, max_turn: 0.5, max_force: 20, max_torque: 2}
filters: {force_cutoff: 10}  # eq. 27: the default windows, 16.7 ms (10 ms on the wrist) at any rate
controller: {type: impedance}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}
  - {t: 0.4, axes: [0, 0, 0.05, 0, 0, 0]}
  - {t: 2.5, axes: [0, 0, 0, 0, 0, 0]}

# What the run must show (forcelab test assets): no hybrid switch (impedance control has no force
# axis), contact at 1.41 s (5 cm: 4 cm at 0.1 m/s, then the creep at 1 cm/s; within 0.05 s,
# 0.5 mm of creep) without a bounce, and a press where the spring in series with the table puts
# it, K k_e/(K + k_e) 11 mm = 10 N, within 0.5 N (5 %: the 11 mm is where the creep ends, 0.3 mm
# of it is 0.27 N; seen 10.02 N).
expect:
  - {count: mode_switches, equal: 0}
  - {metric: first_contact, near: 1.41, tol: 0.05}
  - {count: contact_losses, max: 0}
  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 0.5}
  - {safety_stop: none}
