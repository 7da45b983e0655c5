# The paper's integral gains (Kfi 22.5, Kv 10 N s/m), tuned on the real arm's plant, on forcelab's
# arm: with an effective mass of about 10 kg at the tool the contact loop m s^3 + Kv s^2 + k s +
# Kfi k needs Kv > m Kfi = 225 N s/m, so it oscillates and grows until the safety filter stops the
# run (summary.json: safety_stop "measured force limit"; the file expects it, so exit 0).
# Compare integral.yaml.
duration: 4.0
arm: {model: assets/arms/ddarm2.urdf}
controller: {type: integral, gains: {Kfi: 22.5, Kv: 10}}
input:
  - {t: 0.0, axes: [0, 0, 0.5, 0, 0, 0]}

# What the run must show (forcelab test assets): the paper's finding on this plant, up to the
# stop (what the arm does after it is the stop's hold, not the finding). Kv < m Kfi: the contact
# oscillates and grows. The first bounce after touch-down peaks below 60 N (seen 41 N; the
# passive peak at 0.1 m/s is about 32 N), the oscillation throws the tool off the table in the
# 0.6 s before the stop (contact 0 there; it lost contact at 0.57, 0.79 and 1.08 s), its force
# passes 100 N in the last 0.5 s before the stop (seen 153 N: growth, against 41 N at first),
# and the safety filter stops it on the measured force limit (150 N) within 2 s of touching
# down (seen 0.9 s). A stop the file expects is not a failure: the run exits 0.
expect:
  - {signal: TrueForc, axis: z, stat: max, after: contact, from: 0, to: 0.4, max: 60}
  - {signal: contact, stat: min, after: safety_stop, from: -0.6, to: 0, max: 0}
  - {signal: TrueForc, axis: z, stat: max, after: safety_stop, from: -0.5, to: 0, min: 100}
  - {safety_stop: measured force limit, after: contact, from: 0, to: 2}
