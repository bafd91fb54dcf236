# The folds of the forced Duffing oscillator's frequency response, one continuation in omega per
# forcing amplitude A (docs/user-guide.md, "swimcont sweep"): cells.csv lists each cell's folds.
model:
  plugin: duffing
  parameters: {omega: 1.0, c: 0.2, k: 1.0, b: 0.1, A: 0.5}
sweep:
  job: continue
  values: {A: [0.5, 1.0, 2.0]}
continue:
  parameter: omega
  range: [0.5, 3.0]
  start: {transient_periods: 30}
  mesh: {ntst: 40, ncol: 4}
output: duffing_continue_folds
