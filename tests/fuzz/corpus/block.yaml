# Block style, anchors and comments.
duration: 2
rates:
  control: 300
  physics: 3000
controller:
  type: pd_filtered
  gains:
    Kfp: &p [0.5, 0.5, 0.5, 0.1, 0.1, 0.1]
    Kfd: 0.01
events:
  - t: 1.0
    controller:
      type: integral
      gains:
        Kfi: 10
  - t: 1.5
    zero_sensor: yes
    gains: {Kv: 12}
