# Second-order impedance control with the steady-state approximation (eq. 22): no Jacobian
# inverse, no inverse dynamics, a constant diagonal Cartesian inertia Lambda. The arm starts 5 cm
# above a 1e4 N/m table, the stick lowers it at 0.1 m/s, creeps at 1 cm/s and stops with the
# commanded point 7.7 mm below the table top. What you see: the approach lags the stick more than
# with `impedance` (velocity terms are neglected), contact without a bounce, and a press that
# settles at K k_e/(K + k_e) 7.7 mm = 10 N: in steady state the law is exactly the target spring.
# On z, Lambda comes from the model (12.6 kg) against M = 10 kg, so the contact force is fed back
# like proportional force control with Kfp = Lambda/M - 1 = 0.26, the equivalence the paper
# cites; x, y and rotations use Lambda = M (no force feedback).
duration: 4.0
seed: 1
rates: {control: 300, sensor: 416, joystick: 30, interpolator: 150, physics: 3000}
arm: {model: assets/arms/ddarm2.urdf, q0: [0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0]}
actuator: {torque_scale: 1.0, torque_limit: [300, 300, 150, 40, 40, 40], friction: 0}
sensor: {noise: 0.1, drop: 4}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3}
teleop: {max_speed: 0.2, max_turn: 0.5, max_force: 20, max_torque: 2}
filters: {force_cutoff: 10}  # eq. 27: the default windows, 16.7 ms (10 ms on the wrist) at any rate
controller: {type: impedance_ss}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}
  - {t: 0.4, axes: [0, 0, 0.05, 0, 0, 0]}
  - {t: 2.17, axes: [0, 0, 0, 0, 0, 0]}

# What the run must show (forcelab test assets): no hybrid switch, contact at 1.43 s (the
# approach lags the stick more than with `impedance`: within 0.05 s) without a bounce, and a press
# at the target spring K k_e/(K + k_e) 7.7 mm = 10 N, within 0.6 N (the creep's end at 2.17 s sets
# the 7.7 mm: 0.4 mm of it is 0.5 N; seen 10.44 N).
expect:
  - {count: mode_switches, equal: 0}
  - {metric: first_contact, near: 1.43, tol: 0.05}
  - {count: contact_losses, max: 0}
  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 0.6}
  - {safety_stop: none}
