# Integral force control (eq. 2) with feedforward, approach and press: zero steady-state error even with an inaccurate actuator (try actuator: {torque_scale: 0.85}).
duration: 4.0
seed: 1
arm: {model: assets/arms/ddarm2.urdf}
surface: {stiffness: 1.0e4, damping: 20, friction: 0.3}
controller: {type: integral}
hybrid: {force_axes: [z], to_force: 2.0, from_force: 1.0, switching: bidirectional}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}    # 0.1 m/s down in free space, 10 N once in contact

# What the run must show (forcelab test assets; README "Scenarios as tests"). 10 N commanded
# (deflection 0.5 x max_force 20 N). The mean true force over the last 0.5 s within 0.2 N (2 %):
# the 0.1 N sensor noise moves a 0.5 s mean by about 0.01 N and the loop has settled 2 s after
# contact; contact at 0.5 s: 5 cm at 0.1 m/s from the tip's start, within 0.03 s (3 mm: the
# tip's radius and the reader's 30 Hz steps); the hybrid switch turns z to force control once.
# Integral control's finding (eq. 2, the paper's sec. 7): zero steady-state error, the mean of
# TrueForc - RefForc over the metrics' final window within 0.1 N (1 %; seen 0.003 N).
expect:
  - {signal: TrueForc, axis: z, stat: mean, last: 0.5, near: 10, tol: 0.2}
  - {metric: first_contact, near: 0.5, tol: 0.03}
  - {count: mode_switches, equal: 1}
  - {count: contact_losses, max: 0}
  - {safety_stop: none}
  - {metric: steady_error, axis: z, near: 0, tol: 0.1}
