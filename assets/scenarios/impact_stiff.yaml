# Impact on a stiff surface (3e4 N/m at 0.1 m/s): integral control bounces on the first contact
# (contact_losses > 0); at t = 0 switch strategies in the desktop app or edit the type to `impact`
# to see the negative-gain phase hold contact. The force then tracks 10 N.
duration: 3.0
arm: {model: assets/arms/ddarm2.urdf}
surface: {stiffness: 3.0e4, damping: 20, friction: 0.3}
controller: {type: integral}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}

# What the run must show (forcelab test assets). The finding (sec. 6.5): integral control bounces
# on a stiff surface, at least one contact loss on the first touch-down (seen one, at 0.59 s,
# back at 0.64 s); a higher first peak than on the 1e4 N/m table (36 N there): above 45 N (the
# passive peak v sqrt(k m) grows with sqrt(k): 32 N x sqrt(3) = 55 N; seen 58.6 N); and then it
# tracks 10 N: the last 0.5 s mean within 0.3 N (its noise here is 0.16 N: a 0.5 s mean moves
# by about 0.02 N), no safety stop.
expect:
  - {count: contact_losses, min: 1}
  - {metric: peak_force, axis: z, min: 45}
  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 0.3}
  - {safety_stop: none}
