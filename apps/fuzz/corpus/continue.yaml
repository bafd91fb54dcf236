model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 2, A_1: 0.5, A_2: 0, k_1: 0.01, k_2: 1}
continue:
  parameter: omega
  range: [0.085, 10]
  scale: log
  direction: both
  switch: pitchforks
  user_points: [2, 3.5]
  max_points: 2000
  linear_solver: klu
  start:
    symmetric: "true"
    transient_periods: 5
    initial_state: [0, 0]
    run: earlier
    label: 3
    integrator: {relative_tolerance: 1e-10}
  mesh: {ntst: 50, ncol: 4, adapt_every: 3}
  step: {initial: 0.02, min: 1e-6, max: 0.3}
  newton: {tolerance: 1e-10, max_iterations: 8}
  detect:
    bifurcations: true
    zeros: [d, delta_theta]
    extrema: "d, V_bar"
    tolerance: 1e-8
output: out/case4
