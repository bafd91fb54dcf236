model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 1, A_1: 0.5, A_2: 0.5, k_1: 1, k_2: 1, gamma_2: 1.5707963267948966}
simulate:
  initial_state: [2, 0]
  periods: 200
  until_converged: true
  tolerance: 1e-9
  samples_per_period: 100
  integrator: {relative_tolerance: 1e-10, absolute_tolerance: 1e-12, initial_step: 0.001, max_steps: 1000}
output: out/case1
