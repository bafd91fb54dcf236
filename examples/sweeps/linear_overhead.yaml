# The cheapest cell there is (one orbit of the linear oscillator on a coarse mesh, no
# transient), 200 times: what a sweep costs beside its cells (docs/benchmarks.md).
model:
  plugin: linear_oscillator
sweep:
  job: orbit
  linear: {omega: [0.5, 2.0, 200]}
orbit:
  start: {transient_periods: 0}
  mesh: {ntst: 4, ncol: 3}
output: linear_overhead
