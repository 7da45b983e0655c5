# Unfiltered PD force control (eq. 4): the derivative of a noisy force signal. Raise Kfd to 0.05 and the contact goes unstable (the paper's section 6.3).
duration: 4.0
seed: 1
arm: {model: assets/arms/ddarm2.urdf}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3}
controller: {type: pd}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}    # 0.1 m/s down in free space, 10 N once in contact
