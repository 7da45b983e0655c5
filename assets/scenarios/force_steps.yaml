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

# What the run must show (forcelab test assets): integral control tracks the 15 N step with zero
# steady-state error, its mean over 2.0-2.5 s (0.5 s after the step) within 0.3 N (2 %: the slow
# pole Kfi = 6 /s leaves e^-3 of the 10 N step after 0.5 s, seen 14.95 N); the switch to
# proportional control at 3 s is bumpless, the force over the 0.5 s after it stays within 0.5 N
# of 10 N (the noise's peaks are 0.2-0.3 N; a bump of the integrator's state would be newtons);
# the raised gain at 4.5 s still holds 10 N, the mean over the second after it within 0.2 N; no
# loss, no stop.
expect:
  - {signal: TrueForc, axis: z, stat: mean, from: 2.0, to: 2.5, near: 15, tol: 0.3}
  - {signal: TrueForc, axis: z, stat: min, after: switch, from: 0, to: 0.5, min: 9.5}
  - {signal: TrueForc, axis: z, stat: max, after: switch, from: 0, to: 0.5, max: 10.5}
  - {signal: TrueForc, axis: z, stat: mean, after: gains, from: 0.5, to: 1.5, near: 10, tol: 0.2}
  - {count: contact_losses, max: 0}
  - {safety_stop: none}
