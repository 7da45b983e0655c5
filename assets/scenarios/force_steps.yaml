# Force tracking as in the paper's Figures 13/14: approach gently, then the stick commands 5, 15
# and 10 N; at 3 s the strategy switches (bumplessly) from integral to proportional control and
# at 4.5 s the proportional gain is raised: watch RefForc, MezForc and TrueForc.
duration: 6.0
arm: {model: assets/arms/ddarm2.urdf}
controller: {type: integral}
input:
  - {t: 0.0, axes: [0, 0, 0.25, 0, 0, 0]}   # 0.05 m/s down, 5 N on contact
  - {t: 1.5, axes: [0, 0, 0.75, 0, 0, 0]}   # 15 N
  - {t: 2.5, axes: [0, 0, 0.5, 0, 0, 0]}    # 10 N
events:
  - {t: 3.0, controller: {type: proportional, gains: {Kfp: 0.5}}}
  - {t: 4.5, gains: {Kfp: 2.0}}
