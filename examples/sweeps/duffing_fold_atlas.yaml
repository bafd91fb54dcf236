# Where the forced Duffing oscillator's frequency response folds (hysteresis), over forcing
# amplitude A and damping c: one continuation in omega per cell, 8 x 3 cells
# (docs/user-guide.md, "swimcont sweep"; docs/benchmarks.md times it).
model:
  plugin: duffing
  parameters: {omega: 1.0, c: 0.2, k: 1.0, b: 0.1, A: 0.5}
sweep:
  job: continue
  linear: {A: [0.25, 2.0, 8]}
  values: {c: [0.1, 0.2, 0.3]}
continue:
  parameter: omega
  range: [0.5, 3.0]
  start: {transient_periods: 30}
  mesh: {ntst: 40, ncol: 4}
output: duffing_fold_atlas
