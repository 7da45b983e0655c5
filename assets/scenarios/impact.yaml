# Impact control (section 6.5): negative-gain proportional control for 0.15 s from the impact, a 0.15 s blend, then integral control. Compare with integral.yaml on a stiff surface (surface.stiffness 3e4) and count contact_losses in summary.json.
duration: 4.0
seed: 1
arm: {model: assets/arms/ddarm2.urdf}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3}
controller: {type: impact}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}    # 0.1 m/s down in free space, 10 N once in contact
