# A recorded teleoperation session (the desktop app, --record-session): approach the table with
# the right trigger at 0.5 (contact at about 1.4 s, force control at 9.5 N), a force step to
# 15.8 N at 4.4 s (trigger 0.8), release at 7.5 s and lift-off with the left trigger. Integral
# control, the default scenario. Recorded with assets/sessions/press_step_liftoff.pad (the
# virtual gamepad script) on the default scenario: forcelab --virtual-gamepad that.pad
# --record-session this.yaml.
# Replay: forcelab --headless --scenario THIS_FILE --out DIR (the same log.csv); against
# another strategy: --set controller.type=NAME (its own recorded gain changes dropped).
duration: 9.953333333333333
seed: 1
rates: {control: 300, sensor: 416, joystick: 30, interpolator: 150, physics: 3000}
arm: {model: "assets/arms/ddarm2.urdf", q0: [0, -0.3688, 1.191, 0, 0.7486, 0], sensor_frame: "ft_sensor", tool_frame: "tool_tip"}
actuator: {torque_scale: 1, torque_limit: [300, 300, 150, 40, 40, 40], friction: [0, 0, 0, 0, 0, 0]}
sensor: {noise: 0.1, drop: 4, torque_noise_arm: 0.05, resolver_bits: 16}
surface: {type: table, stiffness: 10000, damping: 20, friction: 0.3, position: [0.9, 0, 0.3], size: [0.8, 0.8, 0.05]}
teleop: {max_speed: 0.2, max_turn: 0.5, max_force: 20, max_torque: 2}
filters: {velocity_window: [5, 5, 5, 3, 3, 3], force_cutoff: 10}
controller: {type: integral, gains: {Kfi: [6, 6, 6, 6, 6, 6], Kff: [1, 1, 1, 1, 1, 1], Kv: [60, 60, 200, 1, 1, 0.1], Kp: [1500, 1500, 1500, 30, 30, 3]}}
hybrid: {force_axes: [z], to_force: 2, from_force: 1, switching: bidirectional}
safety: {max_force: 150, max_speed: 2, torque_rate: 20000, overrun_limit: 10}
log: {memory_mb: 256}
input:
  - {t: 0, axes: [0, 0, 0, 0, 0, 0]}
  - {t: 0.5, axes: [0, 0, 0.4736681481529074, 0, 0, 0]}
  - {t: 4.433333333333334, axes: [0, 0, 0.7894544093624363, 0, 0, 0]}
  - {t: 7.5, axes: [0, 0, 0, 0, 0, 0]}
  - {t: 7.8, axes: [0, 0, -0.5789409434716893, 0, 0, 0]}
events:
  []

# What the run must show (forcelab test assets; a replay against another strategy is held to
# the same, or drops them with --no-expect): the operator's press at trigger 0.474 commands
# 9.47 N, held within 0.2 N over 3.5-4.4 s (seen 9.46 N); the step at trigger 0.789 commands
# 15.79 N, within 0.3 N over 6.5-7.5 s (seen 15.81 N; the larger force rings a little more);
# the release and lift-off: one contact loss (after 7.5 s), off the table over the last 0.5 s;
# two mode switches (to force on contact, back on the release); no stop.
expect:
  - {signal: TrueForc, axis: z, stat: mean, from: 3.5, to: 4.4, near: 9.47, tol: 0.2}
  - {signal: TrueForc, axis: z, stat: mean, from: 6.5, to: 7.5, near: 15.79, tol: 0.3}
  - {count: contact_losses, equal: 1}
  - {signal: contact, stat: max, last: 0.5, max: 0}
  - {count: mode_switches, equal: 2}
  - {safety_stop: none}
