model:
  plugin: nlink
  options: {links: 3}
  parameters: {omega: 3, A_1: 0.5, A_2: 0, k_1: 1, k_2: 1}
optimise:
  objective: V_bar
  absolute: true
  variables: {omega: [0.2, 30], k_2: [0.05, 20]}
  at_most: {mean_input_power: 0.01}
  mesh: {ntst: 40}
output: out/case2_optimise
