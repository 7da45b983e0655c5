# First-order impedance / Cartesian PD (eq. 25) on every axis, no force control: the tool is pushed into the table until the commanded point stops (deflection back to 0 at 0.8 s); the force is K times the commanded penetration.
duration: 4.0
seed: 1
arm: {model: assets/arms/ddarm2.urdf}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3}
controller: {type: cartesian_pd}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}    # 0.1 m/s down
  - {t: 0.55, axes: [0, 0, 0, 0, 0, 0]}     # stop: the commanded point is 5 mm inside the table

# What the run must show (forcelab test assets): contact at 0.52 s (5 cm at 0.1 m/s, the tip's
# radius and the reader's first step; within 0.03 s) and a steady press of Kp k_e/(Kp + k_e)
# times the commanded penetration: the command stops 6.7 mm inside the table (RefP z), and
# 1500 N/m in series with 1e4 N/m is 1304 N/m: 8.7 N, within 0.35 N (3 % + 0.1 N: the tool's
# offset read through 16-bit resolvers; seen 8.74 N); no switch, no loss, no stop.
expect:
  - {metric: first_contact, near: 0.52, tol: 0.03}
  - {signal: RefP, axis: z, stat: final, near: 0.0067, tol: 0.0002}
  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 8.7, tol: 0.35}
  - {count: mode_switches, equal: 0}
  - {count: contact_losses, max: 0}
  - {safety_stop: none}
