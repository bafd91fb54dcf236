# A 3 x 4 grid of periodic orbits of the forced Duffing oscillator in (A, omega): one orbit per
# cell (docs/user-guide.md, "swimcont sweep").
model:
  plugin: duffing
  parameters: {omega: 1.0, c: 0.2, k: 1.0, b: 0.1, A: 0.5}
sweep:
  job: orbit
  values: {A: [0.25, 0.5, 1.0]}
  linear: {omega: [0.6, 1.5, 4]}
orbit:
  start: {transient_periods: 30}
  mesh: {ntst: 40, ncol: 4}
output: duffing_orbit_grid
