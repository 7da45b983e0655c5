# Proportional force control (eq. 1), approach and press: with torque_scale 1 it reaches 10 N; set actuator.torque_scale to 0.85 to see eq. 1's steady-state error, raise Kfp to see overshoot and ringing grow.
duration: 4.0
seed: 1
arm: {model: assets/arms/ddarm2.urdf}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3}
controller: {type: proportional}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}    # 0.1 m/s down in free space, 10 N once in contact
