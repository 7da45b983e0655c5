# Second-order low-pass force control (eq. 6), approach and press.
duration: 4.0
seed: 1
arm: {model: assets/arms/ddarm2.urdf}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3}
controller: {type: lowpass2}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}    # 0.1 m/s down in free space, 10 N once in contact
