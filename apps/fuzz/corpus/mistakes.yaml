model:
  plugin: "nlink"
  options: {links: 1.5, links: 2}
  parameters: {omega: .nan, A_1: !!str 0.5}
simulate:
  periods: -3
  initial_state: [a, [1], {b: 2}]
  tolerance: ~
continue: {parameter: [omega], range: 3, detect: {zeros: [[d]], extrema: [d, d]}}
output:
