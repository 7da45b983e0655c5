# The base scenario of the stability sweeps: the default press (integral control, 1e4 N/m), but
# the table raised to 2 mm under the tool and a slow approach (0.02 m/s: deflection 0.1 of
# max_speed 0.2), so the contact starts without an impact (its passive peak, v sqrt(k m), is
# about 7 N here against 32 N at the default 0.1 m/s) and what the maps show is the controller's
# stability, not the bounce of a fast touch-down. The same deflection commands 10 N on contact
# (0.1 of max_force 100 N).
duration: 4.0
seed: 1
rates: {control: 300, sensor: 416, joystick: 30, interpolator: 150, physics: 3000}
arm: {model: assets/arms/ddarm2.urdf, q0: [0.0, -0.3688, 1.1910, 0.0, 0.7486, 0.0]}
actuator: {torque_scale: 1.0, torque_limit: [300, 300, 150, 40, 40, 40], friction: 0}
sensor: {noise: 0.1, drop: 4}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3, position: [0.9, 0, 0.348]}
teleop: {max_speed: 0.2, max_turn: 0.5, max_force: 100, max_torque: 2}
filters: {force_cutoff: 10}  # eq. 27: the default windows, 16.7 ms (10 ms on the wrist) at any rate
controller: {type: integral}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.1, 0, 0, 0]}

# What the run must show (forcelab test assets). Contact at 0.14 s (the table 2 mm under the
# tool at 0.02 m/s, after the reader's first 30 Hz step; within 0.03 s); no impact to bounce on
# (the passive peak v sqrt(k m) is about 7 N), so the force rises to the 10 N command without an
# impact peak: below 12 N (seen 10.3 N); settled on 10 N within 0.2 N over the last 0.5 s (the
# 0.1 N noise moves a 0.5 s mean by about 0.01 N); no loss, no stop.
expect:
  - {metric: first_contact, near: 0.14, tol: 0.03}
  - {metric: peak_force, axis: z, max: 12}
  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 0.2}
  - {count: contact_losses, max: 0}
  - {safety_stop: none}
