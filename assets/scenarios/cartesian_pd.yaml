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
