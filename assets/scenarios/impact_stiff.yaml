# Impact on a stiff surface (3e4 N/m at 0.1 m/s): integral control bounces on the first contact
# (contact_losses > 0); at t = 0 switch strategies in the desktop app or edit the type to `impact`
# to see the negative-gain phase hold contact. The force then tracks 10 N.
duration: 3.0
arm: {model: assets/arms/ddarm2.urdf}
surface: {stiffness: 3.0e4, damping: 20, friction: 0.3}
controller: {type: integral}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}
