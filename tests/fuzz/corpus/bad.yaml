duration: .nan
rates: {control: 300, physics: 200, extra: 1}
hybrid: {force_axes: [z, q], to_force: 1, from_force: 2}
input:
  - {t: 1, axes: [0, 0, 2, 0, 0, 0]}
  - {t: 0, axes: [0, 0]}
